#!/usr/bin/python3
"""Cross-checks `mrio eval --json` against an independent implementation, in numpy and scipy, of the
absolute pose error as evo (github.com/MichaelGrupp/evo) computes it:

- association: the shorter trajectory's stamps each take the nearest stamp of the longer one
  (the second, i.e. the estimate, counts as longer only when strictly longer), kept when |dt| <= max_diff;
- alignment of the estimate: 'origin' left-multiplies by ref[0] * est[0]^-1; 'se3'/'sim3' use
  Umeyama on the matched positions (x = estimate, y = reference), scale only for sim3;
- errors: translation |p_est - p_ref|, rotation angle of R_ref^T R_est (scipy rotvec norm), degrees;
- statistics: rmse, mean, median, population std, min, max.

`--save-results` archives are read as evo's load_res_file reads them (zipfile, numpy.load) and checked
against the same implementation: info.json with evo's title, stats.json, error_array, timestamps,
seconds_from_start, distances_from_start, distances, alignment_transformation_sim3, and the synchronised
trajectories.

Random trajectories with noise, drift, clock offsets and unequal rates are generated with a fixed seed.
usage: evo_reference.py MRIO WORK_DIR
"""
import io
import json
import os
import subprocess
import sys
import zipfile

import numpy as np
from scipy.spatial.transform import Rotation

MRIO, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
rng = np.random.default_rng(20261213)


def random_trajectory(n, dt, t0):
    t = t0 + dt * np.arange(n)
    s = np.linspace(0, rng.uniform(5, 15), n)
    a, b, c = rng.uniform(1, 4, 3)
    pos = np.stack([a * np.sin(0.5 * s), b * np.sin(0.9 * s + 0.3), 0.2 * c * np.sin(0.3 * s)], axis=1)
    rotvec = np.stack([0.1 * np.sin(s), 0.1 * np.cos(0.7 * s), 0.6 * s], axis=1)
    return t, pos, Rotation.from_rotvec(rotvec)


def write_tum(path, t, pos, rot):
    q = rot.as_quat()  # x y z w
    with open(path, "w") as f:
        for k in range(len(t)):
            f.write("%.9f %s %s %s %s %s %s %s\n" % ((t[k],) + tuple(repr(float(v)) for v in pos[k]) +
                                                    tuple(repr(float(v)) for v in q[k])))


def read_tum(path):
    d = np.loadtxt(path)
    return d[:, 0], d[:, 1:4], Rotation.from_quat(d[:, 4:8])


def associate(t_ref, t_est, max_diff):
    est_longer = len(t_est) > len(t_ref)
    short, long_ = (t_ref, t_est) if est_longer else (t_est, t_ref)
    i_s, i_l = [], []
    for i, ts in enumerate(short):
        d = np.abs(long_ - ts)
        j = int(np.argmin(d))
        if d[j] <= max_diff:
            i_s.append(i)
            i_l.append(j)
    return (i_s, i_l) if est_longer else (i_l, i_s)


def umeyama(x, y, with_scale):
    n = x.shape[1]
    mx, my = x.mean(axis=1), y.mean(axis=1)
    sigma_x = np.sum((x - mx[:, None]) ** 2) / n
    cov = (y - my[:, None]) @ (x - mx[:, None]).T / n
    u, d, vt = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[2, 2] = -1
    r = u @ s @ vt
    c = np.trace(np.diag(d) @ s) / sigma_x if with_scale else 1.0
    return r, my - c * r @ mx, c


def reference_ape(ref_path, est_path, align, max_diff):
    tr, pr, rr = read_tum(ref_path)
    te, pe, re = read_tum(est_path)
    ir, ie = associate(tr, te, max_diff)
    pr, rr, pe, re = pr[ir], rr[ir], pe[ie], re[ie]
    if align == "origin":
        T0r = np.eye(4); T0r[:3, :3] = rr[0].as_matrix(); T0r[:3, 3] = pr[0]
        T0e = np.eye(4); T0e[:3, :3] = re[0].as_matrix(); T0e[:3, 3] = pe[0]
        A = T0r @ np.linalg.inv(T0e)
        R, t, c = A[:3, :3], A[:3, 3], 1.0
    elif align in ("se3", "sim3"):
        R, t, c = umeyama(pe.T, pr.T, align == "sim3")
    else:
        R, t, c = np.eye(3), np.zeros(3), 1.0
    pe = (c * (R @ pe.T)).T + t
    re = Rotation.from_matrix(R) * re
    trans = np.linalg.norm(pe - pr, axis=1)
    rot = np.degrees(np.linalg.norm((rr.inv() * re).as_rotvec(), axis=1))
    def stats(e):
        return {"rmse": float(np.sqrt(np.mean(e ** 2))), "mean": float(np.mean(e)), "median": float(np.median(e)),
                "std": float(np.std(e)), "min": float(np.min(e)), "max": float(np.max(e))}
    A = np.eye(4)
    A[:3, :3], A[:3, 3] = c * R, t
    extra = {"trans": trans, "t_est": te[ie], "p_ref": pr, "p_est": pe, "A": A}
    return len(ir), stats(trans), stats(rot), extra


def accumulated(x):
    return np.concatenate(([0.0], np.cumsum(np.linalg.norm(x[1:] - x[:-1], axis=1))))


# evo's titles of a translational APE (evo/main_ape.py), by alignment
TITLES = {"none": "\n(not aligned)", "origin": "\n(with origin alignment)",
          "se3": "\n(with SE(3) Umeyama alignment)", "sim3": "\n(with Sim(3) Umeyama alignment)"}


def check_archive(path, align, ref_file, est_file, trans, extra, case):
    """The archive read as evo's load_res_file reads it (zip of info.json, stats.json, .npy arrays, .tum
    trajectories), against the independent implementation."""
    bad = []
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        info, stats = json.loads(z.read("info.json")), json.loads(z.read("stats.json"))
        arrays = {n[:-4]: np.load(io.BytesIO(z.read(n))) for n in names if n.endswith(".npy")}
        tum = {n: np.loadtxt(io.StringIO(z.read(n).decode())) for n in names if n.endswith(".tum")}
    if info != {"title": "APE w.r.t. translation part (m)" + TITLES[align], "ref_name": ref_file,
                "est_name": est_file, "label": "APE (m)"}:
        bad.append("info.json %s" % info)
    e = extra["trans"]
    want = dict(trans, sse=float(np.sum(e ** 2)))
    if set(stats) != set(want) or any(abs(stats[k] - want[k]) > 1e-9 for k in want):
        bad.append("stats.json %s vs %s" % (stats, want))
    expect = {"error_array": e, "timestamps": extra["t_est"], "seconds_from_start": extra["t_est"] - extra["t_est"][0],
              "distances_from_start": accumulated(extra["p_ref"]), "distances": accumulated(extra["p_est"])}
    if align != "none":
        expect["alignment_transformation_sim3"] = extra["A"]
    if set(arrays) != set(expect):
        bad.append("arrays %s" % sorted(arrays))
    for k, v in expect.items():  # times to 1 us: the files hold seconds near 1.6e9, where doubles step 0.24 us
        if k in arrays and (arrays[k].shape != v.shape or arrays[k].dtype != np.float64 or
                            not np.allclose(arrays[k], v, rtol=0, atol=1e-6 if k == "timestamps" else 1e-7)):
            bad.append("%s differs" % k)
    r_tum, e_tum = tum.get(os.path.basename(ref_file) + ".tum"), tum.get(os.path.basename(est_file) + ".tum")
    if r_tum is None or e_tum is None or not np.allclose(r_tum[:, 1:4], extra["p_ref"], atol=1e-9) or \
            not np.allclose(e_tum[:, 1:4], extra["p_est"], atol=1e-7) or not np.allclose(e_tum[:, 0], extra["t_est"], atol=1e-6):
        bad.append("trajectories %s" % sorted(tum))
    return ["case %d %s: archive: %s" % (case, align, b) for b in bad]


checks, failures = 0, []
for case in range(12):
    n_ref = int(rng.integers(150, 600))
    t_ref, p_ref, r_ref = random_trajectory(n_ref, 0.05, 1.6e9 + rng.uniform(0, 100))
    # The estimate: same motion, sampled at its own rate and clock offset, with a rigid world offset, scale,
    # random-walk drift and white noise.
    rate = rng.choice([0.05, 0.033, 0.1, 0.0125])
    n_est = int((t_ref[-1] - t_ref[0]) / rate)
    t_est = t_ref[0] + rng.uniform(-0.004, 0.004) + rate * np.arange(n_est)
    t_est = t_est[(t_est >= t_ref[0]) & (t_est <= t_ref[-1])]
    def interp(tq):
        p = np.stack([np.interp(tq, t_ref, p_ref[:, k]) for k in range(3)], axis=1)
        from scipy.spatial.transform import Slerp
        return p, Slerp(t_ref, r_ref)(tq)
    p_est, r_est = interp(t_est)
    drift = np.cumsum(rng.normal(0, 0.003, (len(t_est), 3)), axis=0)
    p_est = p_est + drift + rng.normal(0, 0.01, p_est.shape)
    r_est = r_est * Rotation.from_rotvec(rng.normal(0, 0.01, (len(t_est), 3)))
    W = Rotation.from_rotvec(rng.normal(0, 1.0, 3))
    scale = rng.uniform(0.8, 1.2) if case % 3 == 0 else 1.0
    p_est = (W.as_matrix() @ (scale * p_est).T).T + rng.normal(0, 2.0, 3)
    r_est = W * r_est
    ref_file, est_file = os.path.join(WORK, "ref%d.tum" % case), os.path.join(WORK, "est%d.tum" % case)
    write_tum(ref_file, t_ref, p_ref, r_ref)
    write_tum(est_file, t_est, p_est, r_est)
    for align in ("none", "origin", "se3", "sim3"):
        max_diff = [0.01, 0.02, 0.005][case % 3]
        archive = os.path.join(WORK, "res%d_%s.zip" % (case, align))
        p = subprocess.run([MRIO, "eval", "--gt", ref_file, "--est", est_file, "--align", align, "--max-dt",
                            str(max_diff), "--json", "--save-results", archive], capture_output=True, text=True)
        if p.returncode != 0:
            checks += 1
            failures.append("case %d %s: mrio failed: %s" % (case, align, p.stderr))
            continue
        got = json.loads(p.stdout)
        n, trans, rot, extra = reference_ape(ref_file, est_file, align, max_diff)
        checks += 2
        failures += check_archive(archive, align, ref_file, est_file, trans, extra, case)
        if got["matched"] != n:
            failures.append("case %d %s: matched %d, reference %d" % (case, align, got["matched"], n))
            continue
        for name, want, tol in (("ate_trans_m", trans, 1e-6), ("ate_rot_deg", rot, 1e-5)):
            for stat, v in want.items():
                checks += 1
                # Agreement is asked to 1e-6 m and 1e-5 deg; both implementations agree far closer.
                if abs(got[name][stat] - v) > tol * 1e-3:
                    failures.append("case %d %s: %s.%s = %.12g, reference %.12g" %
                                    (case, align, name, stat, got[name][stat], v))

for f in failures:
    print("FAIL:", f)
print("%d passed, %d failed" % (checks - len(failures), len(failures)))
sys.exit(1 if failures else 0)
