#!/usr/bin/python3
"""`mrio sweep --slurm` on a real single-node Slurm: munged, slurmctld and slurmd started on localhost with
their configuration in the work folder (as root, as CI runs).

1. A sweep submitted as an array of 4 tasks, watched with `mrio sweep-status --wait`, merged by its
   dependent merge job: the merged cells equal the unsharded sweep's in every column but the runtime.
2. A second submission with one running task cancelled midway: status names it stopped with its cells so
   far, the merge job still runs (on the cells there are) and reports cells missing; resubmitting reruns
   only that shard, keeps the rows it had, reads the first submission's --cache, and the merge then equals
   the unsharded sweep.
3. A resubmission while the sweep's jobs are queued is refused; another --array-size on a split folder too.

Skipped (exit 77) with the reason where Slurm or munge is not installed or the test is not root.

usage: slurm_test.py MRIO SOURCE_DIR WORK_DIR
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import free_port, from_argv, wait_for  # noqa: E402

SKIP = 77


def skip(why):
    print(f"SKIPPED: {why}")
    sys.exit(SKIP)


for tool in ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel"):
    if not shutil.which(tool) and not os.path.exists(f"/usr/sbin/{tool}"):
        skip(f"{tool} not found (tools/install-deps installs slurmctld, slurmd, slurm-client and munge)")
if os.geteuid() != 0:
    skip("the single-node cluster runs its daemons as root (SlurmUser=root); run the test as root")

MRIO, SRC, WORK, T = from_argv(timeout=300)
check = T.check
WORK = os.path.abspath(WORK)
CLUSTER = os.path.join(WORK, "cluster")


def sbin(tool):
    return shutil.which(tool) or f"/usr/sbin/{tool}"


def gone(pid):
    """The process has exited (a zombie nobody reaps, as under a container's init, counts as exited)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


class Cluster:
    """munged + slurmctld + slurmd on 127.0.0.1 with every file under CLUSTER."""

    def __init__(self):
        for d in ("munge", "state", "spool", "log"):
            os.makedirs(os.path.join(CLUSTER, d))
        key = os.path.join(CLUSTER, "munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        self.munge_socket = os.path.join(CLUSTER, "munge", "socket")
        self.conf = os.path.join(CLUSTER, "slurm.conf")
        host = socket.gethostname().split(".")[0]
        cpus = min(2, os.cpu_count() or 1)
        with open(self.conf, "w") as f:
            f.write(f"""ClusterName=mrio-test
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={self.munge_socket}
CredType=cred/munge
StateSaveLocation={CLUSTER}/state
SlurmdSpoolDir={CLUSTER}/spool
SlurmctldPidFile={CLUSTER}/slurmctld.pid
SlurmdPidFile={CLUSTER}/slurmd.pid
SlurmctldLogFile={CLUSTER}/log/slurmctld.log
SlurmdLogFile={CLUSTER}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=600
SchedulerParameters=batch_sched_delay=0
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""")
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        subprocess.run([sbin("munged"), "--force", f"--key-file={key}", f"--socket={self.munge_socket}",
                        f"--pid-file={CLUSTER}/munge/munged.pid", f"--log-file={CLUSTER}/munge/munged.log",
                        f"--seed-file={CLUSTER}/munge/seed"], check=True, env=self.env)
        subprocess.run([sbin("slurmctld"), "-i"], check=True, env=self.env)
        subprocess.run([sbin("slurmd")], check=True, env=self.env)
        wait_for("the node to be idle", lambda: "idle" in self.out("sinfo", "--noheader", "--format=%T"), 60)

    def out(self, *argv):
        return subprocess.run(argv, capture_output=True, text=True, env=self.env, timeout=60).stdout

    def mrio(self, *args):
        p = subprocess.run([MRIO, *args], capture_output=True, text=True, env=self.env, timeout=600)
        return p.returncode, p.stdout, p.stderr

    def stop(self):
        subprocess.run(["scancel", "--full", "--user=root"], env=self.env, capture_output=True)
        try:
            wait_for("the queue to empty", lambda: self.out("squeue", "--noheader").strip() == "", 60)
        except RuntimeError as e:
            print(e)
        for pid_file in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
            try:
                with open(os.path.join(CLUSTER, pid_file)) as f:
                    pid = int(f.read().strip())
                os.kill(pid, signal.SIGTERM)
            except (OSError, ValueError):
                continue
            try:  # slurmctld saves its state first; nothing of the test outlives it
                wait_for(f"{pid_file} to exit", lambda: gone(pid), 20)
            except RuntimeError:
                os.kill(pid, signal.SIGKILL)


def rows(d):
    """cell id -> the row without its runtime column."""
    with open(os.path.join(d, "cells.csv")) as f:
        lines = f.read().splitlines()
    return {int(l.split(",")[0]): l.rsplit(",", 1)[0] for l in lines[2:]}


def last_status(text):
    """The last of the statuses `sweep-status --wait` printed (each starts with a 'sweep DIR:' line)."""
    return "sweep " + re.split(r"(?m)^sweep ", text)[-1]


def finished_rows(path):
    """Rows of a cells.csv being written, a torn last line not counted."""
    if not os.path.exists(path):
        return 0
    with open(path) as f:
        return max(0, f.read().count("\n") - 2)


def runtimes(d):
    with open(os.path.join(d, "cells.csv")) as f:
        return {int(l.split(",")[0]): l.rsplit(",", 1)[1] for l in f.read().splitlines()[2:]}


# 4 settings x 6 seeds = 24 cells: 6 per task, about a second each, so a task can be cancelled midway.
spec = os.path.join(WORK, "spec.yaml")
with open(spec, "w") as f:
    f.write(f"""scenarios: [{SRC}/scenarios/t1_lab_circle.yaml]
seeds: [1, 2, 3, 4, 5, 6]
parameters:
  association.max_value_m2: [0.09, 0.25, 1.0]
""")

cluster = Cluster()
try:
    full = os.path.join(WORK, "full")
    rc, so, se = cluster.mrio("sweep", spec, "--out", full, "--jobs", "2", "--quiet", "--no-figures")
    check(rc == 0, f"unsharded sweep exit {rc}: {se}")
    ref = rows(full)
    check(len(ref) == 24, f"unsharded sweep has {len(ref)} cells, expected 24")

    # 1. The whole sweep as an array of 4.
    arr = os.path.join(WORK, "array")
    # Its tasks read the unsharded sweep's datasets (the cache is content-addressed, so any sweep's will do).
    rc, so, se = cluster.mrio("sweep", spec, "--out", arr, "--slurm", "--array-size", "4", "--cache",
                              os.path.join(full, "datasets"))
    check(rc == 0 and "submitted job array" in so and "4 tasks" in so, f"submission: exit {rc}: {so} {se}")
    rc, so, se = cluster.mrio("sweep", spec, "--out", arr, "--slurm")
    check(rc == 1 and "still" in se and "sweep-status" in se, f"a resubmission while queued: exit {rc}: {se}")
    rc, so, se = cluster.mrio("sweep-status", arr, "--wait", "--interval", "1")
    check(rc == 0, f"sweep-status --wait exit {rc}: {so[-800:]} {se}")
    check("shard" in so and "cells/s" in so and "ETA" in so, f"status shows no progress line: {so[:600]}")
    last = last_status(so)
    check("24/24 cells done" in last and "4 complete" in last and "merge job" in last and ": done" in last,
          f"final status: {last}")
    check(rows(arr) == ref, "the merged array differs from the unsharded sweep (runtime aside)")
    for k in range(1, 5):
        check(len(rows(os.path.join(arr, f"shard-{k}"))) == 6, f"shard {k} does not hold its 6 cells")
        with open(os.path.join(arr, "slurm", f"task-{k - 1}.log")) as f:
            log = f.read()
        check("datasets: 0 simulated" in log, f"task {k - 1} simulated instead of reading --cache: {log[-400:]}")
    rc, so, se = cluster.mrio("sweep", spec, "--out", arr, "--slurm", "--array-size", "3")
    check(rc == 1 and "split into 4 shards" in se, f"another --array-size: exit {rc}: {se}")

    # 2. Task 2 (shard 3) cancelled once it has a row, then a resume.
    cut = os.path.join(WORK, "cancelled")
    cache = ["--cache", os.path.join(full, "datasets")]
    rc, so, se = cluster.mrio("sweep", spec, "--out", cut, "--slurm", "--array-size", "4", *cache)
    check(rc == 0, f"second submission: exit {rc}: {se}")
    job = so.split("submitted job array ")[1].split()[0]
    shard3 = os.path.join(cut, "shard-3", "cells.csv")
    wait_for("shard 3's first cell", lambda: finished_rows(shard3) >= 1, 120, 0.05)
    subprocess.run(["scancel", f"{job}_2"], env=cluster.env, check=True)
    rc, so, se = cluster.mrio("sweep-status", cut, "--wait", "--interval", "1")
    check(rc == 1, f"sweep-status --wait on a sweep with a cancelled task: exit {rc}, expected 1")
    last = last_status(so)
    kept = rows(os.path.join(cut, "shard-3"))
    check(1 <= len(kept) < 6, f"the cancelled shard holds {len(kept)} cells, expected some of its 6")
    check(f"shard 3/4: stopped, {len(kept)}/6 cells" in last, f"status does not name the stopped shard: {last}")
    check("resume" in last and "--slurm" in last, f"status does not say how to resume: {last}")
    merged = rows(cut)
    check(len(merged) == 18 + len(kept), f"the merge after the cancel holds {len(merged)} cells")
    before = runtimes(os.path.join(cut, "shard-3"))
    # The resume names no --cache: it reads the one the first submission named.
    rc, so, se = cluster.mrio("sweep", spec, "--out", cut, "--slurm")
    check(rc == 0 and "1 of 4 shards to run" in so and "(1 tasks)" in so, f"resume submission: exit {rc}: {so} {se}")
    check(f"datasets: {cache[1]}, as the first submission" in so, f"the resume does not say which cache it reads: {so}")
    rc, so, se = cluster.mrio("sweep-status", cut, "--wait", "--interval", "1")
    check(rc == 0, f"sweep-status --wait after the resume: exit {rc}: {so[-600:]}")
    with open(os.path.join(cut, "slurm", "task-2.log")) as f:
        log = f.read()
    check("datasets: 0 simulated" in log, f"the resumed task simulated instead of reading the cache: {log[-400:]}")
    after = runtimes(os.path.join(cut, "shard-3"))
    check(all(after[i] == before[i] for i in before), "the resume reran cells the cancelled task had finished")
    check(rows(cut) == ref, "the resumed array's merge differs from the unsharded sweep")
finally:
    cluster.stop()

T.finish()
