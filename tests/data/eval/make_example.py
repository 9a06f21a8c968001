#!/usr/bin/python3
"""Generates the shipped example pair for `mrio eval` (gt.tum, est.tum): a 10 m indoor loop at 20 Hz,
about 0.5 m/s, and an estimate with a slow heading drift, a random-walk position drift and white noise,
in a world frame rotated and shifted from the reference's. Python standard library only, fixed seed,
so the files regenerate byte for byte:  /usr/bin/python3 tests/data/eval/make_example.py
"""
import math
import os
import random

here = os.path.dirname(os.path.abspath(__file__))
rng = random.Random(42)


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def quat_axis(axis, angle):
    s = math.sin(angle / 2)
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2))


def rotate(q, v):
    x, y, z, _ = quat_mul(quat_mul(q, (v[0], v[1], v[2], 0.0)), (-q[0], -q[1], -q[2], q[3]))
    return (x, y, z)


t0 = 1700000000.0
n = 420  # 21 s at 20 Hz
gt, est = [], []
drift = [0.0, 0.0, 0.0]
yaw_drift = 0.0
world = quat_axis((0.0, 0.0, 1.0), 0.7)
world_t = (1.5, -0.8, 0.1)
for k in range(n):
    t = t0 + 0.05 * k
    s = 2 * math.pi * k / n
    # A rounded rectangle-like loop (superellipse), 3.6 x 1.8 m half-axes: ~10 m around.
    x = 1.8 * math.copysign(abs(math.cos(s)) ** 0.6, math.cos(s))
    y = 0.9 * math.copysign(abs(math.sin(s)) ** 0.6, math.sin(s))
    z = 0.02 * math.sin(3 * s)
    s2 = 2 * math.pi * (k + 1) / n
    xn = 1.8 * math.copysign(abs(math.cos(s2)) ** 0.6, math.cos(s2))
    yn = 0.9 * math.copysign(abs(math.sin(s2)) ** 0.6, math.sin(s2))
    yaw = math.atan2(yn - y, xn - x)
    q = quat_axis((0.0, 0.0, 1.0), yaw)
    gt.append((t, (x, y, z), q))
    yaw_drift += 0.0004 + rng.gauss(0, 0.0005)
    drift = [d + rng.gauss(0, 0.002) for d in drift]
    pe = (x + drift[0] + rng.gauss(0, 0.01), y + drift[1] + rng.gauss(0, 0.01), z + drift[2] + rng.gauss(0, 0.005))
    pe = rotate(quat_axis((0, 0, 1), yaw_drift), pe)
    qe = quat_mul(quat_axis((0, 0, 1), yaw_drift + rng.gauss(0, 0.005)), q)
    pw = rotate(world, pe)
    est.append((t + rng.uniform(-0.003, 0.003), (pw[0] + world_t[0], pw[1] + world_t[1], pw[2] + world_t[2]),
                quat_mul(world, qe)))


def write(name, rows):
    with open(os.path.join(here, name), "w") as f:
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for t, p, q in rows:
            f.write("%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n" % ((t,) + tuple(p) + tuple(q)))


write("gt.tum", gt)
write("est.tum", est)
