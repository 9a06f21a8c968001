#!/usr/bin/python3
"""The ROS node `mrio_ros` on a real ROS master on localhost, fed by `rosbag play` on the simulated clock,
its output recorded by `rosbag record` and read back with Debian's python3-rosbag.

1. An exported simulated bag (header stamps equal to the receive times): the published poses equal
   `mrio run` on `mrio import-rosbag` of the same bag, every stamp and number; the node's recording of its
   stream equals the imported dataset byte for byte; TF and the map are published.
2. The real handheld bag (ti_mmwave_rospkg clouds with unset stamps, an IMU on another clock): every message
   reaches the pipeline; the node's recording holds the imported dataset's values, on times within a few
   milliseconds of the importer's (the node has only receive times and its first second to choose the IMU's
   offset, the importer the whole bag); the published poses equal `mrio run` on that recording.
3. Bad parameters (a missing config file, an unknown variant) end the node with a message naming them.

PART is `sim` (1 and 3) or `real` (2): ctest runs them as two tests, each with its own master on its own
port, so that they wait for their bags side by side.

usage: ros_node_test.py MRIO MRIO_ROS SOURCE_DIR WORK_DIR PART
"""
import os
import signal
import statistics
import subprocess
import sys
import time
import xmlrpc.client

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
MRIO_ROS = sys.argv.pop(2)
PART = sys.argv.pop(4) if len(sys.argv) > 4 else ""
if PART not in ("sim", "real"):
    sys.exit(f"usage: ros_node_test.py MRIO MRIO_ROS SOURCE_DIR WORK_DIR sim|real (got {PART!r})")
from cli_util import free_port, from_argv, wait_for  # noqa: E402

import rosbag  # noqa: E402

MRIO, SRC, WORK, T = from_argv(timeout=300)
check, run = T.check, T.run
REAL = os.path.join(SRC, "..", "shared", "data", "real")
RADAR = "/ti_mmwave/radar_scan_pcl"


PORT = free_port()
MASTER = f"http://127.0.0.1:{PORT}"
ENV = dict(os.environ, ROS_MASTER_URI=MASTER, ROS_HOSTNAME="127.0.0.1", ROS_HOME=os.path.join(WORK, "ros_home"),
           ROS_LOG_DIR=os.path.join(WORK, "ros_log"), ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
ENV.pop("ROS_IP", None)
master = xmlrpc.client.ServerProxy(MASTER)


def subscribers(topic):
    _, _, (_, subs, _) = master.getSystemState("/ros_node_test")
    return next((nodes for t, nodes in subs if t == topic), [])


def stop(proc, timeout=30):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    return proc.returncode


def clear_node_params():
    """Private parameters stay on the master after the node leaves: each run starts without the last's."""
    if master.hasParam("/ros_node_test", "/mrio")[2]:
        master.deleteParam("/ros_node_test", "/mrio")


def log(name):
    return open(os.path.join(WORK, name + ".log"), "w")


def play(name, bag, params, imu_topic, rate):
    """Starts the node and a recorder, plays the bag on the simulated clock, stops both; returns the
    node's exit code, its log text and the recorded bag's path."""
    out = os.path.join(WORK, name + ".out.bag")
    clear_node_params()
    recorder = None
    node_log = os.path.join(WORK, name + ".node.log")
    with open(node_log, "w") as nl:
        node = subprocess.Popen([MRIO_ROS] + [f"_{k}:={v}" for k, v in params.items()], env=ENV, stdout=nl,
                                stderr=subprocess.STDOUT)
    try:
        wait_for("the node's subscriptions", lambda: subscribers(RADAR) and subscribers(imu_topic))
        recorder = subprocess.Popen(["rosbag", "record", "-O", out, "/mrio/odometry", "/mrio/odometry_revised",
                                     "/mrio/map", "/tf"], env=ENV,
                                    stdout=log(name + ".record"), stderr=subprocess.STDOUT)
        wait_for("the recorder's subscriptions", lambda: subscribers("/mrio/odometry") and subscribers("/tf"))
        # Only the two topics the node reads: --wait-for-subscribers waits for every topic played.
        p = subprocess.run(["rosbag", "play", "--clock", "--hz=200", "-r", str(rate), "-d", "0.5",
                            "--wait-for-subscribers", bag, "--topics", RADAR, imu_topic], env=ENV,
                           stdout=log(name + ".play"), stderr=subprocess.STDOUT, timeout=120)
        check(p.returncode == 0, f"{name}: rosbag play exited {p.returncode}")
        time.sleep(1.0)  # the last messages in flight
    finally:
        rc = stop(node)
        if recorder:
            stop(recorder)
    # `rosbag record` is a wrapper: its recorder closes the bag (renaming OUT.active to OUT) a moment later.
    wait_for("the recorded bag", lambda: os.path.exists(out) and not os.path.exists(out + ".active"))
    return rc, open(node_log).read(), out


def published(bag_path):
    """The recorded /mrio/odometry (each pose replaced by its /mrio/odometry_revised one where the filter went
    back and ran the scan again, as mrio run does), /tf, the last /mrio/map and the number of revised poses."""
    odom, tf, last_map, revised = [], [], None, {}
    with rosbag.Bag(bag_path) as b:
        for topic, m, _ in b.read_messages():
            if topic == "/mrio/odometry":
                odom.append(m)
            elif topic == "/mrio/odometry_revised":
                revised[stamp_text(m.header.stamp)] = m
            elif topic == "/tf":
                tf.extend(m.transforms)
            else:
                last_map = m
    stamps = {stamp_text(m.header.stamp) for m in odom}
    check(all(k in stamps for k in revised), "a revised pose of a scan never published")
    return [revised.get(stamp_text(m.header.stamp), m) for m in odom], tf, last_map, len(revised)


def tum(path):
    """estimate.tum rows as (stamp text, [tx ty tz qx qy qz qw])."""
    rows = []
    for line in open(path):
        if line.strip() and not line.startswith("#"):
            f = line.split()
            rows.append((f[0], [float(x) for x in f[1:]]))
    return rows


def stamp_text(stamp):
    return f"{stamp.secs}.{stamp.nsecs:09d}"


def check_poses_equal(name, odom, est):
    check(len(odom) == len(est) and len(est) > 0, f"{name}: {len(odom)} poses published, mrio run has {len(est)}")
    bad = 0
    for m, (t, v) in zip(odom, est):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        if stamp_text(m.header.stamp) != t or [p.x, p.y, p.z, q.x, q.y, q.z, q.w] != v:
            bad += 1
            if bad <= 3:
                print(f"{name}: {stamp_text(m.header.stamp)} {[p.x, p.y, p.z, q.x, q.y, q.z, q.w]} != {t} {v}")
    check(bad == 0, f"{name}: {bad} of {len(est)} published poses differ from mrio run's")


def csv_rows(path):
    with open(path) as f:
        return [line.rstrip("\n").split(",") for line in f]


def mrio_run(dataset, out):
    rc, _, se = run("run", dataset, "--variant", "milli-rio", "--out", out, "--no-figures", "--quiet")
    check(rc == 0, f"mrio run {dataset}: {se}")
    return tum(os.path.join(out, "milli-rio", "estimate.tum"))


def simulated_bag():
    """1. An exported simulated bag: exactly mrio run on its import."""
    ds = os.path.join(WORK, "sim_ds")
    bag = os.path.join(WORK, "sim.bag")
    calib = os.path.join(WORK, "sim.calib.yaml")
    rc, _, se = run("simulate", os.path.join(SRC, "scenarios", "default_fast.yaml"), "--out", ds, "--quiet")
    check(rc == 0, f"simulate: {se}")
    rc, _, se = run("export-rosbag", ds, "--out", bag, "--format", "ti_mmwave")
    check(rc == 0, f"export-rosbag: {se}")
    imported = os.path.join(WORK, "sim_imported")
    rc, _, se = run("import-rosbag", bag, "--radar-topic", RADAR, "--imu-topic", "/imu", "--calib", calib,
                    "--out", imported)
    check(rc == 0, f"import-rosbag: {se}")
    est = mrio_run(imported, os.path.join(WORK, "sim_run"))
    recorded = os.path.join(WORK, "sim_recorded")
    rc, text, out = play("sim", bag, {"platform_calib": calib, "record_dir": recorded}, "/imu", rate=1)
    check(rc == 0, f"sim: the node exited {rc}: {text}")
    odom, tf, last_map, n_revised = published(out)
    check(n_revised == 0, f"sim: {n_revised} poses revised (no learned model fell back)")
    check_poses_equal("sim", odom, est)
    for f in ("imu.csv", "radar.csv", "radar_frames.csv"):
        check(open(os.path.join(recorded, f), "rb").read() == open(os.path.join(imported, f), "rb").read(),
              f"sim: the node's {f} differs from import-rosbag's")
    check(all(m.header.frame_id == "odom" and m.child_frame_id == "base_link" for m in odom), "sim: frame ids")
    check(len(tf) == len(odom) and all(t.header.stamp == m.header.stamp and
                                       t.transform.translation.x == m.pose.pose.position.x
                                       for t, m in zip(tf, odom)), "sim: one TF per pose, the same pose")
    cov_ok = all(all(m.pose.covariance[7 * i] > 0 for i in range(6)) and
                 all(abs(m.pose.covariance[6 * i + j] - m.pose.covariance[6 * j + i]) <= 1e-12 * (1 + abs(m.pose.covariance[6 * i + j]))
                     for i in range(6) for j in range(6)) for m in odom)
    check(cov_ok, "sim: pose covariances symmetric with positive variances")
    speeds = [abs(m.twist.twist.linear.x) for m in odom[len(odom) // 2:]]
    check(statistics.median(speeds) > 0.1, f"sim: body velocity published (median |vx| {statistics.median(speeds):.3f} m/s)")
    check(last_map is not None and last_map.width > 100 and last_map.header.frame_id == "odom",
          f"sim: a map published ({last_map.width if last_map else 0} points)")


def real_bag():
    """2. The real handheld bag."""
    real_bag = os.path.join(REAL, "ti_mmwave_rospkg_demo.bag")
    real_calib = os.path.join(REAL, "ti_mmwave_rospkg_demo.calib.yaml")
    imu_topic = "/sensor_platform/imu"
    imported = os.path.join(WORK, "real_imported")
    rc, _, se = run("import-rosbag", real_bag, "--radar-topic", RADAR, "--imu-topic", imu_topic, "--calib",
                    real_calib, "--out", imported)
    check(rc == 0, f"import-rosbag real: {se}")
    recorded = os.path.join(WORK, "real_recorded")
    # The topics come from the platform calibration file.
    rc, text, out = play("real", real_bag, {"platform_calib": real_calib, "record_dir": recorded}, imu_topic, rate=2)
    check(rc == 0, f"real: the node exited {rc}: {text}")
    check("412 radar messages (412 fed, 0 dropped), 8270 IMU messages (8270 fed, 0 dropped), 412 poses" in text,
          f"real: every message fed and every scan posed: {text[-600:]}")
    for f, time_col in (("imu.csv", 0), ("radar.csv", 0), ("radar_frames.csv", 0)):
        a, b = csv_rows(os.path.join(imported, f)), csv_rows(os.path.join(recorded, f))
        same = len(a) == len(b) and all(x[:time_col] + x[time_col + 1:] == y[:time_col] + y[time_col + 1:]
                                        for x, y in zip(a, b))
        check(same, f"real: the node's {f} holds other values than import-rosbag's")
        dt = [(int(y[time_col]) - int(x[time_col])) * 1e-9 for x, y in zip(a[1:], b[1:])]
        print(f"real: {f}: node time - imported time: median {statistics.median(dt) * 1e3:.2f} ms, "
              f"range {min(dt) * 1e3:.2f} .. {max(dt) * 1e3:.2f} ms")
        if f == "imu.csv":
            # One offset for the whole stream, chosen on its first second: a constant shift.
            check(max(dt) - min(dt) < 1e-9 and abs(dt[0]) < 0.02, f"real: IMU times shifted by {dt[0]:.4f} s")
        else:
            check(abs(statistics.median(dt)) < 0.02, f"real: radar times {statistics.median(dt):.4f} s off")
    est = mrio_run(recorded, os.path.join(WORK, "real_run_recorded"))
    odom, _, _, n_revised = published(out)
    # The hand's sway makes the motion check fall back as the walk starts and go back a window, 20 scans
    # (docs/filter.md).
    check(n_revised == 20, f"real: {n_revised} poses revised, the rewind ran 20 scans again")
    check_poses_equal("real", odom, est)
    # For the record: how far the stream's clock choices move the estimate from the import's (not asserted).
    mrio_run(imported, os.path.join(WORK, "real_run_imported"))
    rc, so, _ = run("eval", "--gt", os.path.join(WORK, "real_run_imported", "milli-rio", "estimate.tum"), "--est",
                    os.path.join(WORK, "real_run_recorded", "milli-rio", "estimate.tum"), "--align", "none",
                    "--max-dt", "0.06")
    print("real: the node's poses against mrio run on the imported bag:\n" + so)


def bad_parameters():
    """3. Bad parameters."""
    for params, expect in (({"config": os.path.join(WORK, "no_such.yaml")}, "no_such.yaml"),
                           ({"variant": "bogus"}, "milli-rio-doppler")):
        clear_node_params()
        p = subprocess.run([MRIO_ROS] + [f"_{k}:={v}" for k, v in params.items()], env=ENV, capture_output=True,
                           text=True, timeout=60)
        check(p.returncode == 1 and expect in p.stdout + p.stderr,
              f"bad {params}: exit {p.returncode}, {(p.stdout + p.stderr)[-400:]}")


master_proc = subprocess.Popen(["rosmaster", "--core", "-p", str(PORT)], env=ENV, stdout=log("master"),
                               stderr=subprocess.STDOUT)
wait_for("the ROS master", lambda: master.getSystemState("/ros_node_test")[0] == 1)
master.setParam("/ros_node_test", "/use_sim_time", True)

try:
    if PART == "sim":
        simulated_bag()
        bad_parameters()
    else:
        real_bag()
finally:
    stop(master_proc)

T.finish()
