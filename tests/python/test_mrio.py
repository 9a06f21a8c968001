"""The Python module `mrio` as a user runs it, checked against the command line it must agree with.

Run by ctest (python.pytest) with PYTHONPATH=build/python, MRIO (the CLI) and MRIO_SOURCE_DIR set.
"""
import json
import os
import subprocess

import numpy as np
import pytest

import mrio

MRIO = os.environ["MRIO"]
SRC = os.environ["MRIO_SOURCE_DIR"]
SCENARIO = os.path.join(SRC, "scenarios", "default_fast.yaml")


@pytest.fixture(scope="module")
def sim():
    return mrio.simulate(SCENARIO, seed=3)


def cli(*args):
    p = subprocess.run([MRIO, *args], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_simulate_gives_arrays_of_the_documented_shapes(sim):
    t = sim.imu_t_ns
    assert t.dtype == np.int64 and t.ndim == 1 and len(t) > 1000
    assert np.all(np.diff(t) > 0)
    assert sim.imu_gyro.shape == (len(t), 3) and sim.imu_accel.shape == (len(t), 3)
    assert np.all(np.isfinite(sim.imu_accel)) and np.all(np.isfinite(sim.imu_gyro))
    scans = sim.scans
    assert len(scans) > 100 and all(np.diff([s.t_ns for s in scans]) > 0)
    s = scans[50]
    assert s.points.shape == (len(s), 3) and s.doppler_mps.shape == (len(s),)
    assert s.truth is not None and len(s.truth["source"]) == len(s) and s.truth["surface_id"].dtype == np.int32
    gt = sim.groundtruth
    assert gt is not None and gt.matrices().shape == (len(gt), 4, 4)
    assert np.allclose(np.linalg.norm(gt.quat_xyzw, axis=1), 1.0)


def test_same_seed_same_data_other_seed_other_data(sim):
    again = mrio.simulate(SCENARIO, seed=3)
    other = mrio.simulate(SCENARIO, seed=4)
    assert np.array_equal(sim.imu_gyro, again.imu_gyro)
    assert np.array_equal(sim.scans[40].points, again.scans[40].points)
    assert not np.array_equal(sim.imu_gyro, other.imu_gyro)


def test_python_simulation_equals_the_cli_one(sim, tmp_path):
    cli("simulate", SCENARIO, "--seed", "3", "--out", str(tmp_path / "cli"), "--quiet")
    ds = mrio.read_dataset(str(tmp_path / "cli"))
    assert np.array_equal(ds.imu_t_ns, sim.imu_t_ns) and np.array_equal(ds.imu_accel, sim.imu_accel)
    assert len(ds.scans) == len(sim.scans)
    assert np.array_equal(ds.scans[70].points, sim.scans[70].points)
    assert np.array_equal(ds.groundtruth.xyz, sim.groundtruth.xyz)


def test_write_then_read_gives_the_same_dataset(sim, tmp_path):
    mrio.write_dataset(str(tmp_path / "ds"), sim)
    back = mrio.read_dataset(str(tmp_path / "ds"))
    assert np.array_equal(back.imu_t_ns, sim.imu_t_ns)
    assert np.array_equal(back.imu_gyro, sim.imu_gyro)
    for k in (0, 33, len(sim.scans) - 1):
        a, b = back.scans[k], sim.scans[k]
        assert a.t_ns == b.t_ns and a.frame == b.frame
        assert np.array_equal(a.points, b.points) and np.array_equal(a.doppler_mps, b.doppler_mps)
        assert a.truth["source"] == b.truth["source"]
    assert np.array_equal(back.T_body_radar, sim.T_body_radar)


def test_a_dataset_built_from_arrays_round_trips(tmp_path):
    ds = mrio.Dataset()
    t = np.arange(0, 2_000_000_000, 5_000_000, dtype=np.int64)
    ds.set_imu(t, np.zeros((len(t), 3)), np.tile([0.0, 0.0, 9.81], (len(t), 1)))
    pts = np.array([[2.0, 0.5, 0.1], [3.0, -1.0, 0.0]])
    ds.scans = [mrio.Scan(100_000_000 * (k + 1), k, pts, np.zeros(2), snr_db=np.array([12.0, 15.5])) for k in range(5)]
    mount = np.eye(4)
    mount[:3, 3] = [0.1, 0.0, 0.2]
    ds.T_body_radar = mount
    ds.source = "recording"
    mrio.write_dataset(str(tmp_path / "a"), ds)
    back = mrio.read_dataset(str(tmp_path / "a"))
    assert np.array_equal(back.imu_t_ns, t) and back.source == "recording"
    assert np.array_equal(back.scans[2].points, pts) and np.array_equal(back.scans[2].snr_db, [12.0, 15.5])
    assert back.scans[2].truth is None and back.groundtruth is None
    assert np.array_equal(back.T_body_radar, mount)


def test_streaming_scan_by_scan_equals_run_and_the_cli(sim, tmp_path):
    pipe = mrio.Pipeline(sim, variant="milli-rio")
    imu_t, gyro, accel = sim.imu_t_ns, sim.imu_gyro, sim.imu_accel
    poses, i = [], 0
    for scan in sim.scans:  # IMU first on equal stamps, as mrio run merges
        while i < len(imu_t) and imu_t[i] <= scan.t_ns:
            pipe.feed_imu(int(imu_t[i]), gyro[i], accel[i])
            i += 1
        poses += pipe.feed_radar(scan)
    while i < len(imu_t):
        pipe.feed_imu(int(imu_t[i]), gyro[i], accel[i])
        i += 1
    poses += pipe.flush()
    assert len(poses) == len(sim.scans)
    assert sum(p["matched"] for p in poses) > 0.5 * len(poses)
    assert pipe.map_points().shape[1] == 3

    whole = mrio.run(sim, "milli-rio")
    est = whole["estimate"]
    assert np.array_equal(est.t_ns, [p["t_ns"] for p in poses])
    assert np.array_equal(est.matrices()[:, :3, 3], np.array([p["T_world_body"][:3, 3] for p in poses]))

    mrio.write_dataset(str(tmp_path / "ds"), sim)
    cli("run", str(tmp_path / "ds"), "--out", str(tmp_path / "run"), "--variant", "milli-rio", "--no-figures", "--quiet")
    cli_est = mrio.read_tum(str(tmp_path / "run" / "milli-rio" / "estimate.tum"))
    mrio.write_tum(str(tmp_path / "py.tum"), est)
    assert open(tmp_path / "py.tum").read() == open(tmp_path / "run" / "milli-rio" / "estimate.tum").read()
    assert len(cli_est) == len(est)
    metrics = json.load(open(tmp_path / "run" / "metrics.json"))
    assert whole["evaluation"]["ate_trans_m"]["rmse"] < 0.5
    assert json.dumps(metrics)  # the CLI wrote its scores too


def test_evaluate_equals_mrio_eval(sim, tmp_path):
    est = mrio.run(sim, "cv")["estimate"]
    mrio.write_tum(str(tmp_path / "gt.tum"), sim.groundtruth)
    mrio.write_tum(str(tmp_path / "est.tum"), est)
    for align in ("se3", "origin"):
        ours = mrio.evaluate(sim.groundtruth, est, alignment=align)
        theirs = json.loads(cli("eval", "--gt", str(tmp_path / "gt.tum"), "--est", str(tmp_path / "est.tum"),
                                "--align", align, "--json"))
        text = json.dumps(theirs)
        assert ours["matched"] > 100
        # the CLI's JSON carries the same numbers, printed shortest round-trip
        assert repr(ours["ate_trans_m"]["rmse"]) in text, (align, ours["ate_trans_m"], text[:400])
        assert repr(ours["rpe"][0]["trans_pct"]["rmse"]) in text


def test_bad_input_raises_with_the_place_and_the_reason(tmp_path):
    with pytest.raises(mrio.Error, match="no_such_folder"):
        mrio.read_dataset(str(tmp_path / "no_such_folder"))
    bad = tmp_path / "bad.tum"
    bad.write_text("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n")
    with pytest.raises(mrio.Error, match="bad.tum:3"):
        mrio.read_tum(str(bad))
    assert issubclass(mrio.Error, ValueError)
    with pytest.raises(mrio.Error, match="not after the previous pose"):
        mrio.Trajectory(np.array([2, 1], dtype=np.int64), np.zeros((2, 3)), np.tile([0, 0, 0, 1.0], (2, 1)))
    with pytest.raises(ValueError, match=r"xyz must have shape \(n, 3\), not \(2, 2\)"):
        mrio.Trajectory(np.array([1, 2], dtype=np.int64), np.zeros((2, 2)), np.tile([0, 0, 0, 1.0], (2, 1)))
    with pytest.raises(mrio.Error, match="norm"):
        mrio.Trajectory(np.array([1], dtype=np.int64), np.zeros((1, 3)), np.array([[0, 0, 0, 2.0]]))
    with pytest.raises(ValueError, match="doppler_mps has 1 values for 2 points"):
        mrio.Scan(1, 0, np.zeros((2, 3)), np.zeros(1))
    with pytest.raises(mrio.Error, match="milli-rio"):
        mrio.Pipeline(variant="bogus")
    with pytest.raises(ValueError, match="alignment"):
        mrio.evaluate(mrio.Trajectory(np.array([1], dtype=np.int64), np.zeros((1, 3)), np.array([[0, 0, 0, 1.0]])),
                      mrio.Trajectory(np.array([1], dtype=np.int64), np.zeros((1, 3)), np.array([[0, 0, 0, 1.0]])),
                      alignment="sim3")


def test_the_module_finds_the_shipped_data_beside_itself():
    assert os.path.isfile(os.path.join(mrio.data_dir(), "models", "motion_lstm.mrio"))
