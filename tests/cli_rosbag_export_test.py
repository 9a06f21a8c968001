#!/usr/bin/python3
"""`mrio export-rosbag` read back by an independent reader (Debian's python3-rosbag) and by
`mrio import-rosbag`: every message's values against the dataset's files, in both cloud layouts
(ti_mmwave, rio), and the round trip export -> import exact where the bag's float32 allows.

usage: cli_rosbag_export_test.py MRIO SOURCE_DIR WORK_DIR
"""
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import from_argv  # noqa: E402

import rosbag

MRIO, SRC, WORK, T = from_argv(timeout=300)
check, run = T.check, T.run


def f32(v):
    return struct.unpack("<f", struct.pack("<f", float(v)))[0]


def csv(path):
    with open(path) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    return rows[0], rows[1:]


ds = os.path.join(WORK, "ds")
rc, _, se = run("simulate", os.path.join(SRC, "scenarios", "default_fast.yaml"), "--out", ds, "--quiet")
check(rc == 0, f"simulate: {se}")
_, imu_rows = csv(os.path.join(ds, "imu.csv"))
_, det_rows = csv(os.path.join(ds, "radar.csv"))
_, frame_rows = csv(os.path.join(ds, "radar_frames.csv"))
gt = [line.split() for line in open(os.path.join(ds, "groundtruth.tum")) if line.strip() and line[0] != "#"]

for fmt, topic in (("ti_mmwave", "/ti_mmwave/radar_scan_pcl"), ("rio", "/radar/scan")):
    bag_path = os.path.join(WORK, fmt + ".bag")
    rc, so, se = run("export-rosbag", ds, "--out", bag_path, "--format", fmt, "--radar-topic", topic)
    check(rc == 0 and os.path.isfile(bag_path) and os.path.isfile(os.path.join(WORK, fmt + ".calib.yaml")),
          f"export-rosbag {fmt}: {rc} {se}")
    bag = rosbag.Bag(bag_path)
    info = bag.get_type_and_topic_info().topics
    want = {topic: ("sensor_msgs/PointCloud2", len(frame_rows)), "/imu": ("sensor_msgs/Imu", len(imu_rows)),
            "/groundtruth/pose": ("geometry_msgs/PoseStamped", len(gt)),
            "/groundtruth/twist": ("geometry_msgs/TwistStamped", len(gt))}
    for name, (typ, n) in want.items():
        check(name in info and info[name].msg_type == typ and info[name].message_count == n,
              f"{fmt}: {name} {typ} x{n}: {info.get(name)}")

    # Radar: every point of every scan, by field name, against radar.csv rounded to float32.
    by_frame = {}
    for r in det_rows:
        by_frame.setdefault(r[1], []).append(r)
    bad = 0
    for k, (_, msg, t) in enumerate(bag.read_messages(topics=[topic])):
        fr = frame_rows[k]
        if k == 0:
            off = {f.name: f.offset for f in msg.fields}
            names = ["x", "y", "z", "intensity", "velocity"] if fmt == "ti_mmwave" else \
                ["x", "y", "z", "snr_db", "v_doppler_mps", "noise_db", "range"]
            check(sorted(off) == sorted(names) and all(f.datatype == 7 for f in msg.fields)
                  and msg.point_step == 32 and msg.height == 1, f"{fmt}: layout {off}")
        stamp = msg.header.stamp.secs * 10**9 + msg.header.stamp.nsecs
        if stamp != int(fr[0]) or t.to_nsec() != int(fr[0]) or msg.width != int(fr[2]):
            bad += 1
            continue
        for i, r in enumerate(by_frame.get(fr[1], [])):
            v = {n: struct.unpack_from("<f", msg.data, i * msg.point_step + o)[0] for n, o in off.items()}
            x, y, z, dop, snr, noise = (float(c) for c in r[2:8])
            if fmt == "ti_mmwave":
                ok = (v["x"], v["y"], v["z"], v["velocity"], v["intensity"]) == tuple(map(f32, (x, y, z, dop, snr)))
            else:  # reve's axes: x right, y forward
                ok = (v["x"], v["y"], v["z"], v["v_doppler_mps"], v["snr_db"], v["noise_db"]) == \
                     (f32(-y), f32(x), f32(z), f32(dop), f32(snr), f32(noise)) and \
                     abs(v["range"] - math.sqrt(x * x + y * y + z * z)) < 1e-5
            bad += not ok
    check(bad == 0, f"{fmt}: {bad} scans or points differ from the dataset")

    # IMU (float64 in the message: exact) and ground truth (exact).
    bad = 0
    for k, (_, msg, t) in enumerate(bag.read_messages(topics=["/imu"])):
        r = imu_rows[k]
        a, w = msg.linear_acceleration, msg.angular_velocity
        bad += (t.to_nsec(), w.x, w.y, w.z, a.x, a.y, a.z) != (int(r[0]), *map(float, r[1:7]))
    check(bad == 0, f"{fmt}: {bad} IMU messages differ from imu.csv")
    bad = 0
    for k, (_, msg, t) in enumerate(bag.read_messages(topics=["/groundtruth/pose"])):
        p, q = msg.pose.position, msg.pose.orientation
        g = gt[k]
        bad += abs(t.to_sec() - float(g[0])) > 1e-6 or (p.x, p.y, p.z, q.x, q.y, q.z, q.w) != tuple(map(float, g[1:8]))
    check(bad == 0, f"{fmt}: {bad} pose messages differ from groundtruth.tum")
    # The twist's speed is the ground truth's central difference (frame-free: |v_body| = |dp| / dt).
    worst = 0.0
    for k, (_, msg, _) in enumerate(bag.read_messages(topics=["/groundtruth/twist"])):
        if 0 < k < len(gt) - 1:
            dp = [float(gt[k + 1][j]) - float(gt[k - 1][j]) for j in (1, 2, 3)]
            dt = float(gt[k + 1][0]) - float(gt[k - 1][0])
            v = msg.twist.linear
            worst = max(worst, abs(math.sqrt(v.x ** 2 + v.y ** 2 + v.z ** 2) - math.sqrt(sum(d * d for d in dp)) / dt))
    check(worst < 1e-3, f"{fmt}: twist speed vs central difference off by {worst} m/s")
    bag.close()

    # Round trip through import-rosbag with the calibration written beside the bag.
    back = os.path.join(WORK, fmt + "_back")
    rc, so, se = run("import-rosbag", bag_path, "--calib", os.path.join(WORK, fmt + ".calib.yaml"), "--out", back)
    check(rc == 0 and se == "", f"import-rosbag {fmt}: {rc} {se}")
    check(open(os.path.join(back, "imu.csv")).read() == open(os.path.join(ds, "imu.csv")).read(),
          f"{fmt}: imu.csv identical after the round trip")
    _, back_frames = csv(os.path.join(back, "radar_frames.csv"))
    check(back_frames == frame_rows, f"{fmt}: radar_frames.csv identical after the round trip")
    _, back_dets = csv(os.path.join(back, "radar.csv"))
    bad = len(back_dets) != len(det_rows)
    for a, b in zip(back_dets, det_rows):
        noise = f32(b[7]) if fmt == "rio" else 0.0  # ti_mmwave_rospkg's layout has no noise field
        bad += a[:2] != b[:2] or tuple(map(float, a[2:8])) != (*map(f32, b[2:7]), noise)
    check(bad == 0, f"{fmt}: {bad} detections differ after the round trip (beyond float32)")

# The calibration reads back to the rig: T_imu_radar = T_body_imu^-1 T_body_radar (here a pure offset).
rc, _, _ = run("import-rosbag", os.path.join(WORK, "rio.bag"), "--calib", os.path.join(WORK, "rio.calib.yaml"),
               "--out", os.path.join(WORK, "calib_check"))
ds_yaml = open(os.path.join(ds, "dataset.yaml")).read()
back_yaml = open(os.path.join(WORK, "calib_check", "dataset.yaml")).read()


def rig(text, key):
    lines = text.split("\n")
    i = next(j for j, line in enumerate(lines) if line.strip() == key + ":")
    return [[float(v) for v in lines[i + 1 + r].strip(" -[]").split(",")] for r in range(4)]


Rb, Ib, Rback = rig(ds_yaml, "T_body_radar"), rig(ds_yaml, "T_body_imu"), rig(back_yaml, "T_body_radar")
# both rotations are the identity in the shipped rig, so T_imu_radar's translation is the difference
expected = [Rb[r][3] - Ib[r][3] for r in range(3)]
check(all(abs(Rback[r][3] - expected[r]) < 1e-12 for r in range(3))
      and all(abs(Rback[r][c] - (r == c)) < 1e-12 for r in range(3) for c in range(3)),
      f"calibration round trip: {Rback} vs translation {expected}")

rc, _, se = run("export-rosbag", ds, "--out", os.path.join(WORK, "no_such_dir", "x.bag"))
check(rc != 0 and "no_such_dir" in se, f"unwritable bag named: {rc} {se}")
T.finish()
