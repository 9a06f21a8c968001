#!/usr/bin/env python3
"""Writes the generalisation set's scenes (issue 15): six indoor places unlike the shipped lab, corridor and
office, for scenarios the estimator was never tuned on. Deterministic (a fixed seed for the clutter), so the
YAML files it writes are the committed ones; run it after editing a layout: python3 make_scenes.py
"""
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))

MATERIALS = {
    "drywall": "{reflectivity: 0.02, specular: 0.2, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}",
    "floor": "{reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}",
    "concrete": "{reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}",
    "metal": "{reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}",
    "wood": "{reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}",
    "cardboard": "{reflectivity: 0.04, specular: 0.1, roughness_deg: 12, roughness_mm: 0.8, scatterers_per_m2: 1.0, scatterer_rcs_dbsm: -12}",
    "glass": "{reflectivity: 0.01, specular: 0.35, roughness_deg: 2, roughness_mm: 0.02, scatterers_per_m2: 0.3, scatterer_rcs_dbsm: -14}",
    "plastic": "{reflectivity: 0.05, specular: 0.1, roughness_deg: 10, roughness_mm: 0.2, scatterers_per_m2: 1.0, scatterer_rcs_dbsm: -10}",
}


def f(v):
    return ("%.3f" % v).rstrip("0").rstrip(".") if isinstance(v, float) else str(v)


def vec(v):
    return "[" + ", ".join(f(float(x)) for x in v) + "]"


class Scene:
    def __init__(self, name, description, comment, height, floor="floor", ceiling="concrete"):
        self.name, self.description, self.comment, self.height = name, description, comment, height
        self.floor, self.ceiling = floor, ceiling
        self.objects, self.used = [], {floor, ceiling}

    def wall(self, name, a, b, material, height=None):
        self.used.add(material)
        self.objects.append("{type: wall, name: %s, from: %s, to: %s, height: %s, material: %s}" % (
            name, vec(a), vec(b), f(float(height or self.height)), material))

    def room(self, x0, y0, x1, y1, material, prefix="wall"):
        self.wall(prefix + "_south", (x0, y0), (x1, y0), material)
        self.wall(prefix + "_east", (x1, y0), (x1, y1), material)
        self.wall(prefix + "_north", (x1, y1), (x0, y1), material)
        self.wall(prefix + "_west", (x0, y1), (x0, y0), material)

    def box(self, name, center, size, material, yaw=None):
        self.used.add(material)
        extra = ", yaw_deg: %s" % f(float(yaw)) if yaw else ""
        self.objects.append("{type: box, name: %s, center: %s, size: %s%s, material: %s}" % (
            name, vec(center), vec(size), extra, material))

    def cylinder(self, name, center, radius, z, material, segments=12):
        self.used.add(material)
        self.objects.append("{type: cylinder, name: %s, center: %s, radius: %s, z: %s, segments: %d, material: %s}" % (
            name, vec(center), f(float(radius)), vec(z), segments, material))

    def mesh(self, name, file, position, yaw, material):
        self.used.add(material)
        self.objects.append("{type: mesh, name: %s, file: %s, position: %s, yaw_deg: %s, material: %s}" % (
            name, file, vec(position), f(float(yaw)), material))

    def write(self):
        lines = ["# " + c for c in self.comment] + ["# Written by make_scenes.py (edit that, not this).",
                 "name: " + self.name, 'description: "%s"' % self.description, "materials:"]
        lines += ["  %s: %s" % (m, MATERIALS[m]) for m in sorted(self.used)]
        lines += ["floor: {material: %s, z: 0.0}" % self.floor, "ceiling: {material: %s, z: %s}" % (self.ceiling, f(float(self.height))),
                  "objects:"]
        lines += ["  - " + o for o in self.objects]
        with open(os.path.join(HERE, self.name + ".yaml"), "w") as out:
            out.write("\n".join(lines) + "\n")


def warehouse(rng):
    s = Scene("warehouse_aisles", "30 x 14 m warehouse: three 24 m rows of 5 m metal racks, pallets, 7 m roof",
              ["Warehouse, 30 x 14 m, 7 m high: three rows of pallet racks (uprights every 2.7 m, beams at four",
               "levels, pallets on some bays) with 2.4 m aisles between. Long, repetitive, metal: aisles look alike."],
              7.0, ceiling="metal")
    s.room(0, 0, 30, 14, "concrete")
    for r, yc in enumerate((3.5, 7.0, 10.5)):
        for k in range(10):
            x = 3.0 + 2.7 * k
            for side in (-0.5, 0.5):
                s.box("rack%d_upright%d_%s" % (r, k, "s" if side < 0 else "n"), (x, yc + side, 2.5), (0.1, 0.1, 5.0), "metal")
            if k == 9:
                break
            for lvl, z in enumerate((0.15, 1.6, 3.05, 4.5)):
                s.box("rack%d_beam%d_%d" % (r, k, lvl), (x + 1.35, yc, z), (2.6, 1.0, 0.08), "metal")
                if lvl < 3 and rng.random() < 0.6:
                    s.box("rack%d_pallet%d_%d" % (r, k, lvl), (x + 1.35 + rng.uniform(-0.3, 0.3), yc, z + 0.65),
                          (rng.uniform(1.0, 1.3), 0.9, rng.uniform(0.8, 1.2)), rng.choice(["wood", "cardboard"]))
    s.box("dock_door", (29.95, 2.0, 1.8), (0.1, 3.0, 3.6), "metal")
    s.box("forklift", (28.2, 12.3, 1.0), (2.2, 1.1, 2.0), "metal", yaw=90)
    s.cylinder("column_w", (1.0, 7.0), 0.2, (0, 7), "concrete")
    return s


def garage(rng):
    s = Scene("pillar_garage", "32 x 24 m underground garage: concrete pillars, parked cars, 2.6 m ceiling",
              ["Underground garage, 32 x 24 m, 2.6 m high: two rows of square pillars, cars parked nose-in along",
               "both walls and in a double row in the middle, two driving lanes. Pillars repeat every 5 m."],
              2.6)
    s.room(0, 0, 32, 24, "concrete")
    for row, y in (("s", 4.9), ("n", 19.1)):
        for k in range(6):
            s.box("pillar_%s%d" % (row, k), (3.0 + 5.0 * k, y, 1.3), (0.6, 0.6, 2.6), "concrete")
    n = 0
    for y, first in ((2.3, 0), (21.7, 0), (10.0, 2), (14.0, 2)):
        for k in range(first, 11):
            if rng.random() < 0.25:
                continue  # an empty bay
            x = 2.0 + 2.6 * k + rng.uniform(-0.15, 0.15)
            s.box("car_%d" % n, (x, y + rng.uniform(-0.2, 0.2), 0.72), (1.8, 4.4, 1.45), "metal", yaw=rng.uniform(-3, 3))
            n += 1
    s.box("ramp_wall", (31.6, 12.0, 1.3), (0.3, 6.0, 2.6), "concrete")
    s.box("stair_core", (1.2, 12.0, 1.3), (2.4, 3.0, 2.6), "concrete")
    s.cylinder("drain_pipe", (31.8, 23.8), 0.08, (0, 2.6), "metal")
    return s


def hall(rng):
    s = Scene("sparse_hall", "20 x 15 m sports hall: bare walls, a few objects, 6 m ceiling",
              ["Sparse hall, 20 x 15 m, 6 m high: smooth walls, a stage, two benches, a basket post and a",
               "cabinet. Few scatterers within range: the association leaves the matcher little."],
              6.0)
    s.room(0, 0, 20, 15, "concrete")
    s.box("stage", (10.0, 14.0, 0.4), (6.0, 2.0, 0.8), "wood")
    s.box("bench_w", (0.4, 5.0, 0.22), (0.4, 3.0, 0.45), "wood")
    s.box("bench_e", (19.6, 9.0, 0.22), (0.4, 3.0, 0.45), "wood")
    s.cylinder("basket_post", (5.5, 7.5), 0.06, (0, 3.05), "metal")
    s.box("cabinet", (17.0, 0.35, 1.0), (1.2, 0.6, 2.0), "metal")
    s.box("door", (19.97, 3.0, 1.05), (0.06, 1.8, 2.1), "metal")
    return s


def office_ring(rng):
    s = Scene("office_floor_ring", "36 x 20 m office floor: a 2.2 m ring corridor around a core of rooms",
              ["Office floor, 36 x 20 m, 2.8 m high: a 2.2 m wide corridor runs round a core of rooms (a 103 m",
               "loop at its centre line), doors on both sides, radiators, pillars, a water cooler, a printer."],
              2.8, ceiling="drywall")
    s.room(0, 0, 36, 20, "drywall", "outer")
    s.room(2.2, 2.2, 33.8, 17.8, "drywall", "core")
    k = 0
    for x in range(4, 34, 5):  # doors on the outer and the core walls, long sides
        for y_out, y_core in ((0.03, 2.23), (19.97, 17.77)):
            s.box("door_%d" % k, (x + rng.uniform(-0.5, 0.5), y_out, 1.05), (0.95, 0.06, 2.1), "metal")
            s.box("door_%d" % (k + 1), (x + 2.5 + rng.uniform(-0.5, 0.5), y_core, 1.05), (0.95, 0.06, 2.1), "metal")
            k += 2
    for y in (6.0, 13.0):  # short sides
        for x_out, x_core in ((0.03, 2.23), (35.97, 33.77)):
            s.box("door_%d" % k, (x_out, y, 1.05), (0.06, 0.95, 2.1), "metal")
            s.box("door_%d" % (k + 1), (x_core, y + 2.0, 1.05), (0.06, 0.95, 2.1), "metal")
            k += 2
    for i, (x, y) in enumerate(((9.0, 0.07), (21.0, 0.07), (15.0, 19.93), (27.0, 19.93))):
        s.box("radiator_%d" % i, (x, y, 0.45), (1.2, 0.1, 0.6), "metal")
    for i, (x, y) in enumerate(((12.0, 2.0), (24.0, 18.0), (2.0, 10.0))):
        s.box("pillar_%d" % i, (x, y, 1.4), (0.4, 0.4, 2.8), "concrete")
    s.cylinder("water_cooler", (35.7, 1.5), 0.16, (0, 1.3), "plastic")
    s.box("printer", (0.35, 17.0, 0.5), (0.6, 0.6, 1.0), "plastic")
    s.cylinder("extinguisher", (18.0, 19.85), 0.08, (0.2, 0.8), "metal")
    return s


def cafeteria(rng):
    s = Scene("cafeteria", "14 x 10 m cafeteria: two rows of tables and chairs, a counter, glass front",
              ["Cafeteria, 14 x 10 m, 3 m high: two rows of tables with metal chairs, a steel counter, a glass",
               "front, two pillars. Dense low clutter, thin legs, a mirror-like front: ghost-rich."],
              3.0, ceiling="drywall")
    s.wall("wall_south", (0, 0), (14, 0), "glass")
    s.wall("wall_east", (14, 0), (14, 10), "drywall")
    s.wall("wall_north", (14, 10), (0, 10), "concrete")
    s.wall("wall_west", (0, 10), (0, 0), "drywall")
    n = 0
    for row, y in enumerate((3.0, 6.2)):
        for k in range(4):
            x = 2.5 + 3.0 * k
            s.box("table_%d_%d" % (row, k), (x, y, 0.37), (1.2, 0.8, 0.74), "wood")
            for dy, yaw in ((-0.65, 0), (0.65, 180)):
                if rng.random() < 0.8:
                    s.mesh("chair_%d" % n, "../meshes/chair.obj", (x + rng.uniform(-0.3, 0.3), y + dy, 0),
                           yaw + rng.uniform(-20, 20), "metal")
                    n += 1
    s.box("counter", (7.0, 9.2, 0.55), (8.0, 0.8, 1.1), "metal")
    s.box("fridge", (12.8, 9.6, 1.0), (1.0, 0.7, 2.0), "metal")
    for i, (x, y) in enumerate(((0.6, 9.0), (13.4, 0.6))):
        s.box("pillar_%d" % i, (x, y, 1.5), (0.4, 0.4, 3.0), "concrete")
    s.cylinder("bin", (0.4, 0.4), 0.2, (0, 0.7), "plastic")
    return s


def tunnel(rng):
    s = Scene("service_tunnel", "40 x 3 m basement service tunnel: pipes, cable trays, cabinets, 2.3 m ceiling",
              ["Basement service tunnel, 40 x 3 m, 2.3 m high: pipes and cable trays along both walls, electrical",
               "cabinets, doors, a pump. Narrow and long, strong metal returns close to the radar."],
              2.3)
    s.room(0, 0, 40, 3, "concrete")
    for i, (y, z, d) in enumerate(((0.25, 2.0, 0.2), (0.3, 1.7, 0.12), (2.75, 2.05, 0.15), (2.8, 0.4, 0.1))):
        s.box("pipe_%d" % i, (20.0, y, z), (39.0, d, d), "metal")
    s.box("tray_n", (20.0, 2.7, 1.6), (39.0, 0.4, 0.06), "metal")
    for i in range(6):
        x = 3.0 + 6.5 * i + rng.uniform(-1, 1)
        s.box("cabinet_%d" % i, (x, 0.2 if i % 2 else 2.8, 0.9), (0.8, 0.4, 1.8), "metal")
    for i, x in enumerate((10.0, 25.0, 37.0)):
        s.box("door_%d" % i, (x, 2.97 if i % 2 else 0.03, 1.0), (0.9, 0.06, 2.0), "metal")
    s.cylinder("pump", (32.0, 2.5), 0.3, (0, 0.9), "metal")
    s.box("end_grille", (39.95, 1.5, 1.2), (0.1, 2.0, 1.8), "metal")
    return s


def ramp(rng):
    s = Scene("garage_ramp", "30 x 5.4 m garage ramp: a 12 m ramp at 6% between two levels, pillars, 3.5 m ceiling",
              ["A garage ramp, 30 x 5.4 m, 3.5 m high: the lower level (z = 0) for 8 m, a 12 m ramp rising 0.72 m",
               "(6%), the upper level (z = 0.72) for 10 m. Pillars along both walls every 5 m, a few cabinets. The",
               "floor the radar sees climbs under it: the floor and height models meet a slope."],
              3.5)
    s.room(0, 0, 30, 5.4, "concrete")
    # The ramp's surface (meshes/garage_ramp.obj, two triangles) and the upper level as a slab.
    os.makedirs(os.path.join(HERE, "meshes"), exist_ok=True)
    with open(os.path.join(HERE, "meshes", "garage_ramp.obj"), "w") as out:
        out.write("# The ramp of garage_ramp.yaml: 12 m long, 5.4 m wide, rising 0.72 m. Written by make_scenes.py.\n"
                  "v 0 0 0\nv 12 0 0.72\nv 12 5.4 0.72\nv 0 5.4 0\nf 1 2 3\nf 1 3 4\n")
    s.mesh("ramp", "meshes/garage_ramp.obj", (8.0, 0.0, 0.0), 0, "floor")
    s.box("upper_level", (25.0, 2.7, 0.36), (10.0, 5.4, 0.72), "floor")
    for i in range(6):
        x = 2.5 + 5.0 * i
        for side, y in (("s", 0.3), ("n", 5.1)):
            s.box("pillar_%s%d" % (side, i), (x, y, 1.75), (0.5, 0.5, 3.5), "concrete")
    for i, (x, y, z0) in enumerate(((4.0, 0.25, 0.0), (23.5, 5.15, 0.72), (28.5, 0.25, 0.72))):
        s.box("cabinet_%d" % i, (x + rng.uniform(-0.3, 0.3), y, z0 + 0.8), (0.8, 0.3, 1.6), "metal")
    return s


if __name__ == "__main__":
    rng = random.Random(15)
    for make in (warehouse, garage, hall, office_ring, cafeteria, tunnel, ramp):
        make(rng).write()
