#!/usr/bin/python3
"""`mrio eval` and `mrio check` as a user runs them: exit codes, stderr messages, JSON shape.

usage: cli_eval_test.py MRIO SOURCE_DIR WORK_DIR
"""
import json
import os
import re
import subprocess
import sys

MRIO, SRC, WORK = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3]
os.makedirs(WORK, exist_ok=True)
failures = []
checks = 0


def run(*args):
    p = subprocess.run([MRIO, *args], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def check(cond, what):
    global checks
    checks += 1
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def write(name, text):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(text)
    return path


gt = os.path.join(SRC, "tests", "data", "eval", "gt.tum")
est = os.path.join(SRC, "tests", "data", "eval", "est.tum")

# No subcommand: usage on stderr, non-zero exit.
rc, out, err = run()
check(rc != 0, "mrio with no subcommand exits non-zero")
check("eval" in (out + err), "mrio with no subcommand lists 'eval'")

# --help for the program and for each subcommand.
for args in (["--help"], ["eval", "--help"], ["check", "--help"]):
    rc, out, err = run(*args)
    check(rc == 0 and "Usage" in out, "mrio %s prints usage and exits 0" % " ".join(args))
rc, out, _ = run("eval", "--help")
for flag in ("--gt", "--est", "--align", "--max-dt", "--json"):
    check(flag in out, "eval --help mentions " + flag)

# The JSON object has every field the issue names.
rc, out, err = run("eval", "--gt", gt, "--est", est, "--json")
check(rc == 0, "eval --json on the shipped example exits 0 (stderr: %s)" % err.strip())
j = json.loads(out) if rc == 0 else {}
check(j.get("matched", 0) > 100, "matched counts the associated poses")
for key in ("ate_trans_m", "ate_rot_deg"):
    for stat in ("rmse", "mean", "median", "std", "min", "max"):
        check(isinstance(j.get(key, {}).get(stat), float), "%s.%s is a number" % (key, stat))
check([r["segment_m"] for r in j.get("rpe", [])] == [1.0, 2.0, 5.0], "rpe has the default 1, 2, 5 m segments")
check(j.get("alignment") == "se3", "default alignment is se3")
# An RPE segment longer than the reference measures nothing: no numbers (not rmse 0.000 with n 0).
rc, out, err = run("eval", "--gt", gt, "--est", est, "--segments", "1", "100")
check(rc == 0 and any(l.startswith("RPE 100 m trans [%]") and l.split()[5] == "-" for l in out.splitlines()),
      "an empty RPE segment prints '-' (%s)" % out.strip().splitlines()[-2:])
rc, out, err = run("eval", "--gt", gt, "--est", est, "--segments", "100", "--json")
e = json.loads(out)["rpe"][0]["trans_pct"] if rc == 0 else {}
check(e.get("count") == 0 and e.get("rmse", 0) is None, "and null statistics in the JSON (%s)" % e)
# Usage errors exit 2 as documented (not CLI11's 105/106), and an unknown command is named.
rc, out, err = run("run")
check(rc == 2, "a missing required argument exits 2 (got %d)" % rc)
rc, out, err = run("eval", "--gt", gt, "--est", est, "--align", "umeyama")
check(rc == 2, "a bad option value exits 2 (got %d)" % rc)
rc, out, err = run("sim")
check(rc == 2 and "unknown command 'sim'; did you mean simulate?" in err, "an unknown command is named (%s)" % err.strip())

# The reference as EuRoC CSV (ns, w-first quaternion) and as KITTI poses with times.txt: the same poses, so
# the same scores as the TUM file; KITTI without times next to a timestamped file is a usage error.
def tum_rows(path):
    rows = []
    for line in open(path):
        if line.strip() and not line.startswith("#"):
            rows.append([float(v) for v in line.split()])
    return rows


def rotation(qx, qy, qz, qw):
    return [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]


ref = tum_rows(gt)
euroc = write("gt_euroc.csv", "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
              "q_RS_y [], q_RS_z []\n" + "".join(
                  "%d,%r,%r,%r,%r,%r,%r,%r\n" % (round(t * 1e9), x, y, z, qw, qx, qy, qz)
                  for t, x, y, z, qx, qy, qz, qw in ref))
kitti = write("gt_kitti.txt", "".join(
    " ".join("%r" % v for row, tr in zip(rotation(qx, qy, qz, qw), (x, y, z)) for v in row + [tr]) + "\n"
    for t, x, y, z, qx, qy, qz, qw in ref))
times = write("gt_times.txt", "".join("%.9f\n" % r[0] for r in ref))
rc, out, _ = run("eval", "--gt", gt, "--est", est, "--json")
want = json.loads(out)["ate_trans_m"]["rmse"] if rc == 0 else None
for args in (["--gt", euroc], ["--gt", euroc, "--gt-format", "euroc"], ["--gt", kitti, "--gt-times", times]):
    rc, out, err = run("eval", *args, "--est", est, "--json")
    got = json.loads(out)["ate_trans_m"]["rmse"] if rc == 0 else None
    check(rc == 0 and want is not None and abs(got - want) < 1e-6,
          "eval %s scores as the TUM reference (%s vs %s; %s)" % (" ".join(args), got, want, err.strip()))
rc, out, err = run("eval", "--gt", kitti, "--est", est)
check(rc == 2 and "--gt-times" in err, "KITTI without times against TUM is a usage error (%d: %s)" % (rc, err.strip()))
rc, out, err = run("eval", "--gt", euroc, "--gt-format", "tum", "--est", est)
check(rc == 1 and euroc + ":2: expected 8 fields" in err, "a format forced wrongly names the line (%s)" % err.strip())

# Each alignment is accepted and reported; the table names what it shows.
for a in ("none", "origin", "origin-yaw", "se3", "sim3"):
    rc, out, _ = run("eval", "--gt", gt, "--est", est, "--align", a, "--json")
    check(rc == 0 and json.loads(out)["alignment"] == a, "--align %s is reported" % a)
    if rc == 0:
        r = json.loads(out)
        check(r["ate_trans_m"]["min"] - 1e-12 <= r["end_error_m"] <= r["ate_trans_m"]["max"] + 1e-12,
              "--align %s: the end-point error is one of the errors (%s)" % (a, r["end_error_m"]))
rc, out, _ = run("eval", "--gt", gt, "--est", est)
check(rc == 0 and "ATE translation [cm]" in out and "RPE 1 m trans [%]" in out, "table output has ATE and RPE rows")

# Errors: to stderr, non-zero, naming file and line.
rc, out, err = run("eval", "--gt", gt, "--est", os.path.join(WORK, "missing.tum"))
check(rc != 0 and out == "" and "missing.tum" in err, "missing --est file is reported on stderr")
bad = write("bad.tum", "1.0 0 0 0 0 0 0 1\n2.0 0 0 zero 0 0 0 1\n")
rc, out, err = run("eval", "--gt", gt, "--est", bad)
check(rc == 1 and (bad + ":2: column 'tz': 'zero' is not a number") in err, "bad TUM row names file:line (%s)" % err.strip())
rc, out, err = run("eval", "--gt", gt, "--est", est, "--align", "umeyama")
check(rc != 0 and "umeyama" in err, "unknown alignment is rejected")
far = write("far.tum", "99999.0 0 0 0 0 0 0 1\n99999.1 0 0 0 0 0 0 1\n99999.2 1 0 0 0 0 0 1\n")
rc, out, err = run("eval", "--gt", gt, "--est", far)
check(rc == 1 and "no estimate pose within" in err, "no association is a clear error")

# mrio check on a folder that is not a dataset.
rc, out, err = run("check", os.path.join(WORK, "nope"))
check(rc == 1 and "not a dataset folder" in err, "check on a missing folder fails clearly")

# mrio simulate: files written, resolved scenario reads back, errors name file and line.
scn = os.path.join(SRC, "scenarios", "default_fast.yaml")
short = write("short.yaml", open(scn).read().replace("../scenes/", os.path.join(SRC, "scenes") + "/")
              .replace("../hardware/", os.path.join(SRC, "hardware") + "/") + "duration: 2.0\n")
out_dir = os.path.join(WORK, "sim")
rc, out, err = run("simulate", short, "--out", out_dir, "--threads", "2")
check(rc == 0 and "points per frame" in out, "simulate runs and reports (%s)" % err.strip())
for f in ("dataset.yaml", "imu.csv", "radar_frames.csv", "radar.csv", "groundtruth.tum", "scenario.yaml", "topview.png",
          "topview.svg", "topview.pdf", "imu.yaml"):
    check(os.path.exists(os.path.join(out_dir, f)), "simulate writes " + f)
# A progress line on stderr (MRIO_PROGRESS_AFTER_S=0 shows it for a run this short), none with --quiet.
env = dict(os.environ, MRIO_PROGRESS_AFTER_S="0")
p = subprocess.run([MRIO, "simulate", short, "--out", os.path.join(WORK, "sim_progress"), "--no-figures"], env=env,
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and "frames 41/41 (100%) elapsed" in p.stderr, "simulate shows its progress (%s)" % p.stderr[-200:])
p = subprocess.run([MRIO, "simulate", short, "--out", os.path.join(WORK, "sim_quiet"), "--no-png", "--quiet"], env=env,
                   capture_output=True, text=True, timeout=300)
check(p.returncode == 0 and p.stderr == "", "simulate --quiet prints nothing on stderr (%s)" % p.stderr[-200:])
# The Kalibr imu.yaml holds the densities dataset.yaml's imu section holds.
def scalars(path, keys):
    out = {}
    for line in open(path):
        k, _, v = line.split("#")[0].partition(":")
        if k.strip() in keys:
            out[k.strip()] = float(v)
    return out


noise_keys = ("update_rate", "gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
              "accelerometer_random_walk")
kal = scalars(os.path.join(out_dir, "imu.yaml"), noise_keys)
check(len(kal) == 5 and kal == scalars(os.path.join(out_dir, "dataset.yaml"), noise_keys),
      "imu.yaml carries dataset.yaml's IMU noise (%s)" % kal)
rc, out, err = run("check", out_dir)
check(rc == 0 and "41 frames" in out, "the simulated dataset validates (%s)" % out.strip().splitlines()[:3])
rc2, _, err2 = run("simulate", os.path.join(out_dir, "scenario.yaml"), "--out", os.path.join(WORK, "sim2"), "--no-png")
check(rc2 == 0, "the resolved scenario.yaml simulates again (%s)" % err2.strip())
check(open(os.path.join(out_dir, "radar.csv")).read() == open(os.path.join(WORK, "sim2", "radar.csv")).read(),
      "the resolved scenario reproduces the same radar bytes")
bad = write("bad_scn.yaml", "name: x\nscene: nowhere.yaml\nradar_config: x.cfg\nrig: {}\ntrajectory: {start: [0, 0], segments: [{type: jump}]}\n")
rc, out, err = run("simulate", bad, "--out", os.path.join(WORK, "bad"))
check(rc == 1 and (bad + ":5: 'trajectory.segments[0].type': unknown segment type 'jump'") in err, "bad scenario names file:line (%s)" % err.strip())
check((bad + ":4: 'rig.T_body_radar': missing required key") in err, "every bad key is reported at once")

# mrio run on the simulated dataset: every variant's estimate and the metrics the issue names.
run_dir = os.path.join(WORK, "run")
rc, out, err = run("run", out_dir, "--out", run_dir)
check(rc == 0 and "milli-rio" in out and "RMSE cm" in out, "run prints the paper-style table (%s)" % err.strip())
m = json.load(open(os.path.join(run_dir, "metrics.json"))) if rc == 0 else {"variants": {}}
for v in ("milli-rio", "icp", "cv", "imu-only", "no-association"):
    check(os.path.exists(os.path.join(run_dir, v, "estimate.tum")), "run writes %s/estimate.tum" % v)
    r = m["variants"].get(v, {})
    check(all(k in r for k in ("ate_trans_m", "ate_rot_deg", "drift_pct", "association", "latency_ms")), "metrics of " + v)
    h = r.get("health", {}).get("updaters", {})
    want = {"gravity", "learned_velocity"} | ({"registration", "standstill"} if v != "imu-only" else set())
    check(want <= set(h), "health of %s names its updaters (%s)" % (v, sorted(h)))
    check(all(u["accepted"] <= u["attempted"] for u in h.values()), "health counts of " + v)
check(m["variants"].get("imu-only", {}).get("association", 0) is None, "imu-only reports no association")
check("registration" not in m["variants"].get("imu-only", {}).get("health", {}).get("updaters", {}),
      "imu-only runs no registration")
check(os.path.exists(os.path.join(run_dir, "groundtruth.tum")), "run writes groundtruth.tum")
check("Filter health" in open(os.path.join(run_dir, "report.md")).read(), "report.md has the health table")
# An inconsistent measurement noise (the gravity update told its readings are 100x better than they are)
# is flagged in metrics.json and warned about on stderr.
tight = write("tight.yaml", "pipeline: {gravity_sigma_mps2: 0.003, gravity_gate_chi2: 1.0e9}\n")
rc, out, err = run("run", out_dir, "--out", os.path.join(WORK, "tight"), "--variant", "milli-rio", "--config", tight,
                   "--no-figures")
mt = json.load(open(os.path.join(WORK, "tight", "metrics.json"))) if rc == 0 else {"variants": {}}
ht = mt["variants"].get("milli-rio", {}).get("health", {})
check(rc == 0 and ht.get("nis_flag") and ht["updaters"]["gravity"]["nis"]["inconsistent"],
      "an inconsistent gravity noise raises the NIS flag (%s)" % ht.get("warnings"))
check("warning: milli-rio: gravity: NIS mean" in err, "and a warning on stderr (%s)" % err.strip()[:300])
# An online calibration (the time offset and extrinsic estimated) writes its result as mrio calibrate does, and
# --calibration reads it back; a run that estimates neither writes none.
online = write("online.yaml", "state: {time_offset: true, extrinsic: true}\n")
rc, out, err = run("run", out_dir, "--out", os.path.join(WORK, "online"), "--variant", "milli-rio", "--config", online,
                   "--no-figures", "--quiet")
cal = os.path.join(WORK, "online", "milli-rio", "calibration.yaml")
check(rc == 0 and os.path.exists(cal), "an online calibration writes calibration.yaml (%s)" % err.strip()[:300])
text = open(cal).read() if os.path.exists(cal) else ""
fs = (json.load(open(os.path.join(WORK, "online", "metrics.json")))["variants"]["milli-rio"]["final_state"]
      if rc == 0 else {})
number = r"[-+]?[0-9.]+(?:e[-+]?[0-9]+)?"
pose = re.search(r"T_body_radar: \{translation: \[(.*)\], rotation_xyzw: \[(.*)\]\}", text)
offset = re.search(r"radar_time_offset_s: (%s)" % number, text)
written = [float(x) for x in re.findall(number, pose.group(1) + " " + pose.group(2))] if pose else []
want = fs.get("T_body_radar", {}).get("translation", []) + fs.get("T_body_radar", {}).get("rotation_xyzw", [])
check(len(written) == 7 and max(abs(x - y) for x, y in zip(written, want)) < 1e-12,
      "its extrinsic is the final state's (%s vs %s)" % (written, want))
check(offset and abs(float(offset.group(1)) - fs.get("radar_time_offset_s", 1e9)) < 1e-15,
      "its time offset is the final state's (%s)" % text)
rc, out, err = run("run", out_dir, "--out", os.path.join(WORK, "reseeded"), "--variant", "milli-rio", "--calibration",
                   cal, "--no-figures", "--quiet")
fs2 = (json.load(open(os.path.join(WORK, "reseeded", "metrics.json")))["variants"]["milli-rio"]["final_state"]
       if rc == 0 else {})
check(rc == 0 and abs(fs2.get("radar_time_offset_s", 1e9) - fs.get("radar_time_offset_s", 0.0)) < 1e-15,
      "--calibration reads it back: the offset, held fixed (%s)" % err.strip()[:300])
check(not os.path.exists(os.path.join(WORK, "reseeded", "milli-rio", "calibration.yaml")),
      "a run that estimates neither block writes no calibration.yaml")
rc, out, err = run("run", out_dir, "--out", os.path.join(WORK, "bogus"), "--variant", "cv", "--variant", "lstm-magic")
check(rc == 1 and "unknown variant 'lstm-magic'" in err and not os.path.exists(os.path.join(WORK, "bogus", "cv")),
      "an unknown variant is a clear error, before any variant runs")

# mrio import-tlv on the real TI recording (beside the repository, in shared/).
dat = os.path.join(SRC, "..", "shared", "data", "real", "xwr68xx_oob_sdk3.3.dat")
if os.path.exists(dat):
    tlv_dir = os.path.join(WORK, "tlv")
    rc, out, err = run("import-tlv", dat, "--out", tlv_dir)
    check(rc == 0 and "101 frames (209-309), 825 points, 0 bad frames" in out, "import-tlv decodes the real stream (%s)" % out.strip())
    rc, out, err = run("check", tlv_dir)
    check(rc == 0 and "101 frames, 825 detections" in out and "4 empty frames" in out, "the imported dataset validates")
    junk = write("junk.dat", "no radar here\n" * 10)
    rc, out, err = run("import-tlv", junk, "--out", os.path.join(WORK, "junk"))
    check(rc == 1 and "no TLV frame found" in err, "a file without frames is a clear error")

# mrio phase-calibrate: the compensated .cfg of a simulated radar, and a reflector it cannot find.
tilt = os.path.join(SRC, "scenarios", "calibration", "cal_lab_figure_eight_tilt.yaml")
cal_cfg = os.path.join(WORK, "device.cfg")
rc, out, err = run("phase-calibrate", tilt, "--out", cal_cfg)
check(rc == 0 and out.startswith("compRangeBiasAndRxChanPhase ") and "deg rms after compensation" in out,
      "phase-calibrate prints the compensation line (%s)" % err.strip())
written = open(cal_cfg).read() if rc == 0 else ""
comp = [l for l in written.splitlines() if l.startswith("compRangeBiasAndRxChanPhase")]
check(len(comp) == 1 and comp[0] == out.splitlines()[0] and len(comp[0].split()) == 26,
      "the written .cfg carries exactly that line")
check("sensorStart" in written and written.index("compRangeBiasAndRxChanPhase") < written.index("sensorStart"),
      "the line precedes sensorStart")
rc, out, err = run("phase-calibrate", tilt, "--out", cal_cfg, "--distance", "40")
check(rc == 1 and "no reflector peak within" in err, "a reflector out of range is a clear error (%s)" % err.strip())

print("%d passed, %d failed" % (checks - len(failures), len(failures)))
sys.exit(1 if failures else 0)
