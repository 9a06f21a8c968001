#!/usr/bin/python3
"""The recorder under kill -9: `mrio live` records from the device emulator (`mrio emulate`) and is killed
with SIGKILL mid-run, three times at different moments; `mrio check --repair` then cuts the torn tail.
Every frame and IMU row that was on disk before the kill reads back byte for byte, the detections of each
such frame are those the emulator sent (the simulation of the same scenario and seed, to the TLV format's
float32 precision), and at most the one frame in flight is lost.

usage: cli_live_kill_test.py MRIO SOURCE_DIR WORK_DIR
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_util import from_argv  # noqa: E402

MRIO, SRC, WORK, T = from_argv(timeout=300)
check, run = T.check, T.run
SCENARIO = os.path.join(SRC, "scenarios", "default_fast.yaml")
CFG = os.path.join(SRC, "hardware", "configs", "awr1843_milli_rio_20fps.cfg")


def read(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return b""


def complete_lines(data):
    """The lines of `data` that end in a newline (a torn last line dropped)."""
    return data[:data.rfind(b"\n") + 1].splitlines(keepends=True)


def detections_by_frame(lines):
    """radar.csv rows (header skipped) grouped by frame number (second column)."""
    out = {}
    for line in lines[1:]:
        out.setdefault(int(line.split(b",")[1]), []).append(line)
    return out


# What the emulator streams: the simulation of the same scenario and seed.
sim = os.path.join(WORK, "sim")
rc, _, se = run("simulate", SCENARIO, "--out", sim)
check(rc == 0, f"simulate exit {rc}: {se}")
sent = detections_by_frame(complete_lines(read(os.path.join(sim, "radar.csv"))))


def points(row):
    """x, y, z, doppler of a radar.csv row."""
    return [float(v) for v in row.split(b",")[2:6]]


def one_kill(k, frames_before_kill):
    out = os.path.join(WORK, f"live{k}")
    log = open(os.path.join(WORK, f"live{k}.log"), "w")
    emu = subprocess.Popen([MRIO, "emulate", SCENARIO, "--speed", "2"], stdout=subprocess.PIPE, text=True)
    try:
        ports = dict(emu.stdout.readline().strip().split(": ", 1) for _ in range(3))
        live = subprocess.Popen([MRIO, "live", "--cli", ports["cli"], "--data", ports["data"], "--imu", ports["imu"],
                                 "--cfg", CFG, "--out", out], stdout=subprocess.DEVNULL, stderr=log)
        frames_path = os.path.join(out, "radar_frames.csv")
        deadline = time.time() + 60
        while len(complete_lines(read(frames_path))) < frames_before_kill + 1 and time.time() < deadline:
            if live.poll() is not None:
                break
            time.sleep(0.005)
        if live.poll() is not None:
            check(False, f"kill {k}: mrio live ended before the kill: {read(log.name).decode()}")
        before = {n: read(os.path.join(out, n)) for n in ("imu.csv", "radar_frames.csv", "radar.csv")}
        live.send_signal(signal.SIGKILL)
        live.wait()
    finally:
        emu.terminate()
        try:
            emu.wait(timeout=30)
        except subprocess.TimeoutExpired:
            emu.kill()
            emu.wait()
            check(False, f"kill {k}: mrio emulate did not end within 30 s of SIGTERM")
        emu.stdout.close()
        log.close()
    after_kill = {n: read(os.path.join(out, n)) for n in before}

    rc, so, se = run("check", out, "--repair")
    check(rc == 0, f"kill {k}: check --repair exit {rc}: {se}")
    repaired = {n: read(os.path.join(out, n)) for n in before}
    for n in before:
        kept = b"".join(complete_lines(before[n]))
        check(repaired[n].startswith(kept), f"kill {k}: {n}: a row on disk before the kill was changed or lost")
    frame_rows = complete_lines(repaired["radar_frames.csv"])[1:]
    frames = [int(r.split(b",")[1]) for r in frame_rows]
    check(len(frames) >= frames_before_kill, f"kill {k}: {len(frames)} frames kept, {frames_before_kill} were on disk")
    det_before = detections_by_frame(complete_lines(before["radar.csv"]))
    det_repaired = detections_by_frame(complete_lines(repaired["radar.csv"]))
    for row in complete_lines(before["radar_frames.csv"])[1:]:
        f, n = int(row.split(b",")[1]), int(row.split(b",")[2])
        check(det_repaired.get(f, []) == det_before.get(f, []), f"kill {k}: frame {f}: its detections changed")
        check(len(det_repaired.get(f, [])) == n, f"kill {k}: frame {f}: {n} detections announced")
    # Nothing but the frame in flight is lost: detections on disk at the kill whose frame row never came.
    det_killed = detections_by_frame(complete_lines(after_kill["radar.csv"]))
    lost = sorted(set(det_killed) - set(frames))
    check(len(lost) <= 1, f"kill {k}: frames {lost} lost, at most the one in flight may be")
    check(set(det_repaired) <= set(frames), f"kill {k}: detections without a frame row survived the repair")
    # And what was kept is what the emulator sent.
    for f in frames:
        got, want = det_repaired.get(f, []), sent.get(f, [])
        same = len(got) == len(want) and all(
            max(abs(a - b) for a, b in zip(points(g), points(w))) < 1e-4 for g, w in zip(got, want))
        check(same, f"kill {k}: frame {f}: detections differ from the simulation the emulator streamed")
        if not same:
            break
    rc, so, se = run("check", out)
    check(rc == 0 and "nothing to repair" not in so, f"kill {k}: the repaired recording does not read: {se}")
    print(f"kill {k}: {len(frames)} frames kept ({frames_before_kill} on disk before the kill), "
          f"{len(lost)} lost in flight; {so.splitlines()[1].strip() if so else ''}")


for k, n in enumerate((8, 21, 34)):
    one_kill(k, n)
T.finish()
