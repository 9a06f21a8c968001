#!/usr/bin/python3
"""`mrio sweep` as a user runs it: a sweep killed midway resumes with only the missing cells, its datasets
read from the cache; two shards (simulating afresh, --no-cache) merged equal the unsharded sweep (every
column but the runtime); a spec change is refused on resume.

usage: cli_sweep_test.py MRIO SOURCE_DIR WORK_DIR
"""
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import from_argv  # noqa: E402

MRIO, SRC, WORK, T = from_argv(timeout=600)
check, run = T.check, T.run


spec = os.path.join(WORK, "spec.yaml")
with open(spec, "w") as f:
    f.write(f"""scenarios: [{SRC}/scenarios/default_fast.yaml]
seeds: [1, 2]
parameters:
  association.max_value_m2: [0.09, 0.25, 1.0]
  association.use_predicted_motion: [true, false]
""")


def rows(d):
    with open(os.path.join(d, "cells.csv")) as f:
        lines = f.read().splitlines()
    return lines[:2], {int(l.split(",")[0]): l.rsplit(",", 1)[0] for l in lines[2:]}


full = os.path.join(WORK, "full")
rc, so, se = run("sweep", spec, "--out", full, "--jobs", "2", "--quiet")
check(rc == 0, f"sweep exit {rc}: {se}")
head, ref = rows(full)
check(len(ref) == 14, f"{len(ref)} cells, expected (1 default + 6) settings x 2 seeds = 14")
check("Best setting by mean ATE" in so, "summary does not name the best setting")
check(os.path.exists(os.path.join(full, "summary.md")), "no summary.md")
for fig in ("heatmap_ghost_fraction.png", "heatmap_matches_per_frame.png", "heatmap_f1.png",
            "heatmap_ate_trans_rmse_m.png", "pareto.png"):
    path = os.path.join(full, fig)
    check(os.path.exists(path) and os.path.getsize(path) > 8000, f"{fig} missing or trivial")
    check(f"]({fig})" in open(os.path.join(full, "report.md")).read(), f"report.md does not show {fig}")
rc, so, se = run("sweep-plot", full, "--spec", spec, "--x", "association.use_predicted_motion", "--y",
                 "association.max_value_m2", "--metric", "recall", "precision")
check(rc == 0 and so.count("wrote") == 2, f"sweep-plot exit {rc}: {se}")
rc, so, se = run("sweep-plot", full, "--spec", spec, "--x", "association.d_tau", "--y", "association.max_value_m2")
check(rc == 1 and "'association.d_tau' is not a parameter" in se, f"sweep-plot of an unswept parameter: {rc} {se}")

# Killed midway: keep 5 finished rows and half of the 6th (torn write), then rerun.
cut = os.path.join(WORK, "cut")
shutil.copytree(full, cut)
with open(os.path.join(cut, "cells.csv")) as f:
    lines = f.read().splitlines(keepends=True)
with open(os.path.join(cut, "cells.csv"), "w") as f:
    f.write("".join(lines[:7]) + lines[7][:20])
rc, so, se = run("sweep", spec, "--out", cut, "--jobs", "2")
check(rc == 0, f"resume exit {rc}: {se}")
check("9/9 cells (5 done before)" in se, f"resume did not run exactly the 9 missing cells: {se[-200:]}")
check("datasets: 0 simulated, 2 from the cache" in so, f"the resume simulated again: {so}")
_, resumed = rows(cut)
check(resumed == ref, "resumed sweep differs from the uninterrupted one")

# Two shards merged equal the unsharded sweep.
for k in (1, 2):
    rc, so, se = run("sweep", spec, "--out", os.path.join(WORK, f"shard{k}"), "--shard", f"{k}/2", "--quiet",
                     "--no-cache")
    check(rc == 0, f"shard {k} exit {rc}: {se}")
    check("datasets: 1 simulated, 0 from the cache" in so, f"--no-cache shard {k} (one seed each): {so}")
    check(not os.path.exists(os.path.join(WORK, f"shard{k}", "datasets")), "--no-cache wrote a cache")
    _, part = rows(os.path.join(WORK, f"shard{k}"))
    check(len(part) == 7, f"shard {k} ran {len(part)} cells, expected 7")
merged = os.path.join(WORK, "merged")
rc, so, se = run("sweep-merge", os.path.join(WORK, "shard1"), os.path.join(WORK, "shard2"), "--spec", spec,
                 "--out", merged)
check(rc == 0, f"merge exit {rc}: {se}")
mhead, m = rows(merged)
check(mhead == head and m == ref, "merged shards differ from the unsharded sweep")

# Another spec on the same folder: refused, nothing overwritten.
spec2 = os.path.join(WORK, "spec2.yaml")
with open(spec2, "w") as f:
    f.write(open(spec).read().replace("[0.09, 0.25, 1.0]", "[0.04, 0.25]"))
rc, so, se = run("sweep", spec2, "--out", full, "--quiet")
check(rc == 1 and "written by another spec" in se, f"spec change on resume: exit {rc}, {se}")
_, again = rows(full)
check(again == ref, "a refused resume changed cells.csv")

# A bad parameter path is named before anything runs.
with open(spec2, "w") as f:
    f.write(open(spec).read().replace("association.max_value_m2", "association.max_valu"))
rc, so, se = run("sweep", spec2, "--out", os.path.join(WORK, "bad"), "--quiet")
check(rc == 1 and "association.max_valu" in se, f"bad path: exit {rc}, {se}")

T.finish()
