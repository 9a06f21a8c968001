#!/usr/bin/python3
"""`mrio import-rosbag` on the real ti_mmwave_rospkg bag, cross-checked message by message against an
independent reader (Debian's python3-rosbag), then `mrio run` on the imported dataset.

usage: cli_rosbag_test.py MRIO SOURCE_DIR WORK_DIR
"""
import json
import math
import re
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import CliTest  # noqa: E402

import rosbag

MRIO, SRC, WORK = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
REAL = os.path.join(SRC, "..", "shared", "data", "real")
BAG = os.path.join(REAL, "ti_mmwave_rospkg_demo.bag")
CALIB = os.path.join(REAL, "ti_mmwave_rospkg_demo.calib.yaml")
os.makedirs(WORK, exist_ok=True)
T = CliTest(MRIO, timeout=300)
check, run = T.check, T.run


out = os.path.join(WORK, "bag_dataset")
rc, so, se = run("import-rosbag", BAG, "--calib", CALIB, "--out", out)
check(rc == 0, f"import-rosbag exit {rc}: {se}")
check(se == "", f"import-rosbag complained: {se}")

# The reference: every cloud's points (float32 fields by name) and every IMU sample, straight from the bag.
bag = rosbag.Bag(BAG)
ref_scans = []
for _, msg, t in bag.read_messages(topics=["/ti_mmwave/radar_scan_pcl"]):
    off = {f.name: f.offset for f in msg.fields}
    pts = []
    for i in range(msg.width * msg.height):
        base = i * msg.point_step
        x, y, z, inten, vel = (struct.unpack_from("<f", msg.data, base + off[k])[0]
                               for k in ("x", "y", "z", "intensity", "velocity"))
        pts.append((x, y, z, vel, inten))
    ref_scans.append((t.to_nsec(), pts))
ref_imu = [(msg.linear_acceleration, msg.angular_velocity)
           for _, msg, _ in bag.read_messages(topics=["/sensor_platform/imu"])]

# What mrio wrote.
rows = {}
with open(os.path.join(out, "radar.csv")) as f:
    next(f)
    for line in f:
        t, frame, x, y, z, dop, snr, _ = line.strip().split(",")
        rows.setdefault(int(t), []).append(tuple(float(v) for v in (x, y, z, dop, snr)))
with open(os.path.join(out, "radar_frames.csv")) as f:
    frames = [line.strip().split(",") for line in f][1:]
check(len(frames) == len(ref_scans), f"{len(frames)} frames, the bag holds {len(ref_scans)}")
worst = 0.0
for (t, pts), fr in zip(ref_scans, frames):
    check(int(fr[0]) == t, f"frame time {fr[0]} is not the bag time {t}")
    got = rows.get(t, [])
    check(len(got) == len(pts), f"scan at {t}: {len(got)} points, the bag holds {len(pts)}")
    for a, b in zip(got, pts):
        worst = max(worst, max(abs(u - v) for u, v in zip(a, b)))
check(worst == 0.0, f"point values differ from the bag's float32 by up to {worst}")
with open(os.path.join(out, "imu.csv")) as f:
    imu = [[float(v) for v in line.split(",")] for line in f if not line.startswith("#")]
check(len(imu) == len(ref_imu), f"{len(imu)} IMU samples, the bag holds {len(ref_imu)}")
dev = max(max(abs(r[4] - a.x), abs(r[5] - a.y), abs(r[6] - a.z), abs(r[1] - w.x), abs(r[2] - w.y), abs(r[3] - w.z))
          for r, (a, w) in zip(imu, ref_imu))
check(dev == 0.0, f"IMU values differ from the bag's by up to {dev}")
# The barometer (the bag's one sensor_msgs/FluidPressure topic, found without being named): every sample's
# pressure as the bag holds it, on the IMU's clock (header stamp + the IMU's offset, the same sensor clock).
ref_baro = [(msg.header.stamp.to_nsec(), msg.fluid_pressure)
            for _, msg, _ in bag.read_messages(topics=["/sensor_platform/baro"])]
ref_imu_stamps = [(msg.header.stamp.to_nsec(), t.to_nsec())
                  for _, msg, t in bag.read_messages(topics=["/sensor_platform/imu"])]
with open(os.path.join(out, "baro.csv")) as f:
    check(next(f).strip() == "t_ns,pressure_pa", "baro.csv header")
    baro = [(int(a), float(b)) for a, b in (line.strip().split(",") for line in f)]
check(len(baro) == len(ref_baro) == 2057, f"{len(baro)} barometer samples, the bag holds {len(ref_baro)}")
check(all(a[1] == b[1] for a, b in zip(baro, ref_baro)), "barometer pressures differ from the bag's")
imu_t = [int(r.split(",")[0]) for r in open(os.path.join(out, "imu.csv")) if not r.startswith("#")]
imu_shift = imu_t[0] - ref_imu_stamps[0][0]
check(all(a[0] - b[0] == imu_shift for a, b in zip(baro, ref_baro)),
      "the barometer is not on the IMU's clock (header stamp + the IMU's offset)")
check("/sensor_platform/baro" in so and "2057 barometer samples" in so, f"import-rosbag output: {so}")

# mrio stats on the real chip: the figures an independent reading of the bag gives (near-field share,
# detection floor), and the ones issue 16 measured that tell it from the simulator (persistence standing
# still 0.74, no point more than 2 Doppler bins off zero standing still, 49.4 points a moving frame).
rc, so, se = run("stats", out)
check(rc == 0, f"stats exit {rc}: {se}")
stat = {l.split("|")[1].strip(): l.split("|")[2].strip() for l in so.splitlines() if l.startswith("| ") and "---" not in l}
all_pts = [p for _, pts in ref_scans for p in pts]
near = sum(1 for p in all_pts if (p[0] ** 2 + p[1] ** 2 + p[2] ** 2) ** 0.5 < 1.0) / len(all_pts)
check(abs(float(stat["points under the near range [share]"]) - near) < 5e-5, f"near share {stat} vs {near:.4f}")
snrs = sorted(p[4] for p in all_pts)
check(float(stat["detection floor [dB SNR]"]) == snrs[int(0.005 * (len(snrs) - 1))], f"floor {stat}")
check(abs(float(stat["persistence, still"]) - 0.74) <= 0.02, f"persistence still: {stat}")
check(stat["points off zero Doppler, still [share]"] == "0.0000", f"off zero: {stat}")
check(abs(float(stat["points per frame, moving"]) - 49.4) <= 1.0, f"points per moving frame: {stat}")
check(stat["Doppler bin [m/s]"].startswith("0.1249 (from the data)"), f"Doppler bin: {stat}")

# The simulator against the chip (issue 16's acceptance): scenarios/realism/r1_bag_handheld.yaml is the bag's
# set-up (the IWR6843AOP array, a .cfg that quantises as the bag's, its mounting, a hand carrying it, a hall
# of its size); mrio stats puts the two side by side, and each figure lies within the bounds of the
# real one. docs/simulator.md states them.
r1 = os.path.join(WORK, "r1_bag_handheld")
rc, so, se = run("simulate", os.path.join(SRC, "scenarios", "realism", "r1_bag_handheld.yaml"), "--out", r1,
                 "--no-figures", "--quiet")
check(rc == 0, f"simulate r1 exit {rc}: {se}")
rc, so, se = run("stats", out, r1)
check(rc == 0, f"stats bag r1 exit {rc}: {se}")
pair = {l.split("|")[1].strip(): (l.split("|")[2].strip(), l.split("|")[3].strip())
        for l in so.splitlines() if l.startswith("| ") and "---" not in l}
num = lambda k: tuple(float(v.split()[0]) for v in pair[k])  # noqa: E731
for key, lo, hi in (("points per frame, moving", 0.5, 2.0), ("median range, moving [m]", 0.67, 1.5),
                    ("Doppler outliers, moving [share of points]", 0.5, 2.0)):
    real, sim = num(key)
    check(lo <= sim / real <= hi, f"{key}: simulated {sim} is {sim / real:.2f} x the bag's {real} (want {lo}-{hi})")
real, sim = num("persistence, still")
check(abs(sim - real) <= 0.15, f"persistence standing still: simulated {sim}, the bag {real} (want +-0.15)")
real, sim = num("median SNR above the floor, moving [dB]")
check(abs(sim - real) <= 5.0, f"median SNR above the floor: simulated {sim} dB, the bag {real} (want +-5 dB)")
real, sim = num("Doppler bin [m/s]")
check(abs(sim - real) < 0.001, f"Doppler bin: simulated {sim}, the bag {real}")
real, sim = num("detection floor [dB SNR]")
check(abs(sim - real) < 1.0, f"detection floor: simulated {sim} dB, the bag {real}")
# The bag reports one return in two adjacent range bins (its range pass groups no peaks), and so does r1's .cfg.
real, sim = num("points in a range pair [share]")
check(real > 0.5 and sim >= 0.5 * real, f"points in a range pair: simulated {sim}, the bag {real}")
# With four people walking in the hall, most Doppler outliers come in clusters (issue 16: over half).
r1_text = open(os.path.join(SRC, "scenarios", "realism", "r1_bag_handheld.yaml")).read()
r1w_yaml = os.path.join(WORK, "r1_walkers.yaml")
with open(r1w_yaml, "w") as f:
    f.write(r1_text.replace("../../", SRC + "/") + "\nwalkers: {count: 4}\n")
r1w = os.path.join(WORK, "r1_walkers")
rc, so, se = run("simulate", r1w_yaml, "--out", r1w, "--no-figures", "--quiet")
check(rc == 0, f"simulate r1 with walkers exit {rc}: {se}")
rc, so, se = run("stats", "--json", out, r1w)
check(rc == 0, f"stats --json bag r1 with walkers exit {rc}: {se}")
js = json.loads(so)
names = [j["dataset"] for j in js]
check(names == ["bag_dataset", "r1_walkers"], f"stats --json datasets: {names}")
clustered = js[1]["outliers_clustered"]
check(clustered > 0.5, f"outliers clustered with 4 walkers: {clustered} (want over 0.5)")
# the JSON holds what the table prints (the bag's column above, at the table's precision)
for key, field, digits in (("points per frame, moving", "points_per_frame_moving", 1),
                           ("persistence, still", "persistence_still", 2),
                           ("points in a range pair [share]", "range_pair_share", 3)):
    check(f"{js[0][field]:.{digits}f}" == pair[key][0],
          f"stats --json {field} {js[0][field]} against the table's {pair[key][0]}")

# mrio run completes on the real data with finite poses for every scan.
run_dir = os.path.join(WORK, "bag_run")
rc, so, se = run("run", out, "--out", run_dir, "--variant", "milli-rio", "milli-rio-doppler", "icp", "doppler-imu")
check(rc == 0, f"run exit {rc}: {se}")
check("no ground truth" in so, "run did not say the input has no ground truth")
report = open(os.path.join(run_dir, "report.md")).read()
check("![topview.png](topview.png)" in report and "![association.png](association.png)" in report,
      "report.md lacks the figures")
check(not os.path.exists(os.path.join(run_dir, "errors.png")), "errors.png drawn without ground truth")
check(all(os.path.exists(os.path.join(run_dir, "topview" + e)) for e in (".svg", ".pdf")) and
      "[topview.svg](topview.svg) [topview.pdf](topview.pdf)" in report, "report.md lacks the vector copies")
# report.md records when, which build and which command made it (and what the dataset says of itself)
check(re.search(r"Run \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ by mrio ([0-9a-f]{12}(-dirty)?|unknown): `\S*mrio run ", report)
      is not None and run_dir in report and "calibration" in report, f"report.md provenance: {report[:400]}")
def read_tum(path):
    with open(path) as f:
        return [[float(x) for x in line.split()] for line in f if line.strip() and not line.startswith("#")]


for v in ("milli-rio", "milli-rio-doppler", "icp", "doppler-imu"):
    poses = read_tum(os.path.join(run_dir, v, "estimate.tum"))
    check(len(poses) == len(ref_scans), f"{v}: {len(poses)} poses for {len(ref_scans)} scans")
    check(all(math.isfinite(x) for p in poses for x in p), f"{v}: non-finite pose")

# Against the peer: ekf_rio's trajectory on this bag (a decimetre-good reference, not truth), over its span.
# The handheld platform moves unlike the learned model's training runs; the motion check sees the model's
# velocity contradict the Doppler once the walk starts and falls back to strapdown with the Doppler velocity
# after going back to the first disagreeing scan (before it, every variant lost the loop: 1.3-1.7 m), and the
# scans run again replace their first poses. The bag's barometer holds the height. Measured: 18.7 and 16.8 cm
# (24.6 and 25.7 before the barometer, the replaced poses, the registration's 0.1 m vertical floor and the
# turn-in-place update). Issue 15's bound is 20 cm, asserted here; one run is deterministic (same code, same
# bytes), but a change of a setting that should not matter moves it by a few cm, so a failure here after such a
# change asks for a look at the bag before a loosening.
REF = os.path.join(REAL, "ti_mmwave_rospkg_demo.ekf_rio.tum")
ref = read_tum(REF)


def path_length(p):
    return sum(math.dist(a[1:4], b[1:4]) for a, b in zip(p, p[1:]))


metrics = json.load(open(os.path.join(run_dir, "metrics.json")))
ates = {}
for v in ("milli-rio", "milli-rio-doppler", "icp", "doppler-imu"):
    rc, so, se = run("eval", "--gt", REF, "--est", os.path.join(run_dir, v, "estimate.tum"), "--align", "se3",
                     "--max-dt", "0.02", "--json")
    check(rc == 0, f"eval {v}: {se}")
    ate = ates[v] = json.loads(so)["ate_trans_m"]["rmse"]
    # the same comparison drawn: both trajectories seen from above (README's figure)
    fig = os.path.join(WORK, v + "_vs_ekf_rio.png")
    rc, so2, se = run("eval", "--gt", REF, "--est", os.path.join(run_dir, v, "estimate.tum"), "--align", "se3",
                      "--max-dt", "0.02", "--plot", fig)
    check(rc == 0 and open(fig, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(fig) > 10000,
          f"eval --plot {v}: {rc} {se}")
    est = read_tum(os.path.join(run_dir, v, "estimate.tum"))
    span = [p for p in est if ref[0][0] - 0.02 <= p[0] <= ref[-1][0] + 0.02]
    ratio = path_length(span) / path_length(ref)
    fb = metrics["variants"][v]["health"]["motion_model_fallback"]
    print(f"real bag vs ekf_rio: {v}: ATE RMSE {ate * 100:.1f} cm, path length ratio {ratio:.3f}, "
          f"fallback at {fb['at_s'] - ref[0][0] if fb else float('nan'):+.1f} s from the reference's start")
    if v == "doppler-imu":  # no learned model to check
        check(fb is None, f"{v}: a fallback without a learned model: {fb}")
        continue
    # the hand's sway gives the learned model away as the walk starts (its roll and pitch rates 3.5x the
    # training data's)
    check(fb is not None and "roll and pitch rates" in fb["reason"] and "went back" in fb["reason"] and
          fb["at_s"] > ref[0][0],
          f"{v}: the motion check did not fall back after the static start: {fb}")
    if v != "icp":
        check(ate < 0.20, f"{v}: ATE RMSE {ate:.3f} m against ekf_rio")
        check(abs(ratio - 1.0) < 0.10, f"{v}: path length {ratio:.3f} of the reference's")
# The Doppler + IMU core alone (ekf_rio's idea in our filter) gains the most from the barometer (32.8 -> 19.9 cm:
# its height was its weak axis: 20.6 cm) and is close behind the full pipeline (milli-rio 18.3 cm,
# milli-rio-doppler 18.2), within the ~4 cm one run of this recording moves by. The README says so; this fails
# a change that makes registration cost more than that.
check(ates["doppler-imu"] < 0.25, f"doppler-imu: ATE RMSE {ates['doppler-imu']:.3f} m against ekf_rio")
check(ates["milli-rio"] < ates["doppler-imu"] + 0.05, f"milli-rio {ates['milli-rio']:.3f} m vs doppler-imu "
      f"{ates['doppler-imu']:.3f} m")

# The IMU's noise from a Kalibr imu.yaml: its densities go into dataset.yaml, the measured rate stays.
kalibr = os.path.join(WORK, "imu.yaml")
with open(kalibr, "w") as f:
    f.write("accelerometer_noise_density: 1.86e-03\naccelerometer_random_walk: 4.33e-04\n"
            "gyroscope_noise_density: 1.87e-04\ngyroscope_random_walk: 2.66e-05\n"
            "rostopic: /sensor_platform/imu\nupdate_rate: 1000.0\n")
noisy = os.path.join(WORK, "bag_dataset_noise")
rc, so, se = run("import-rosbag", BAG, "--calib", CALIB, "--imu-yaml", kalibr, "--out", noisy)
check(rc == 0 and "update_rate 1000 Hz, but the bag's IMU runs at" in se, f"import with --imu-yaml: exit {rc}, {se}")
info = open(os.path.join(noisy, "dataset.yaml")).read()
for key, value in (("gyroscope_noise_density", "0.000187"), ("accelerometer_random_walk", "0.000433")):
    check(f"{key}: {value}" in info, f"dataset.yaml has {key}: {value}")
check("update_rate: 1000" not in info, "the bag's measured IMU rate is kept")
rc, so, se = run("import-rosbag", BAG, "--imu-yaml", os.path.join(SRC, "scenarios", "default_fast.yaml"),
                 "--out", os.path.join(WORK, "y"))
check(rc == 1 and "'update_rate': missing required key" in se, f"a file that is not Kalibr's: exit {rc}, {se}")

# A wrong topic: exit 1 and the topics the bag has.
rc, so, se = run("import-rosbag", BAG, "--radar-topic", "/nope", "--out", os.path.join(WORK, "x"))
check(rc == 1 and "no topic '/nope'; the bag has" in se, f"wrong topic: exit {rc}, stderr {se}")

print(f"{len(ref_scans)} scans, {sum(len(p) for _, p in ref_scans)} points, {len(ref_imu)} IMU samples compared")
T.finish()
