# A garage ramp, 30 x 5.4 m, 3.5 m high: the lower level (z = 0) for 8 m, a 12 m ramp rising 0.72 m
# (6%), the upper level (z = 0.72) for 10 m. Pillars along both walls every 5 m, a few cabinets. The
# floor the radar sees climbs under it: the floor and height models meet a slope.
# Written by make_scenes.py (edit that, not this).
name: garage_ramp
description: "30 x 5.4 m garage ramp: a 12 m ramp at 6% between two levels, pillars, 3.5 m ceiling"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
floor: {material: floor, z: 0.0}
ceiling: {material: concrete, z: 3.5}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [30, 0], height: 3.5, material: concrete}
  - {type: wall, name: wall_east, from: [30, 0], to: [30, 5.4], height: 3.5, material: concrete}
  - {type: wall, name: wall_north, from: [30, 5.4], to: [0, 5.4], height: 3.5, material: concrete}
  - {type: wall, name: wall_west, from: [0, 5.4], to: [0, 0], height: 3.5, material: concrete}
  - {type: mesh, name: ramp, file: meshes/garage_ramp.obj, position: [8, 0, 0], yaw_deg: 0, material: floor}
  - {type: box, name: upper_level, center: [25, 2.7, 0.36], size: [10, 5.4, 0.72], material: floor}
  - {type: box, name: pillar_s0, center: [2.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n0, center: [2.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_s1, center: [7.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n1, center: [7.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_s2, center: [12.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n2, center: [12.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_s3, center: [17.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n3, center: [17.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_s4, center: [22.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n4, center: [22.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_s5, center: [27.5, 0.3, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: pillar_n5, center: [27.5, 5.1, 1.75], size: [0.5, 0.5, 3.5], material: concrete}
  - {type: box, name: cabinet_0, center: [3.929, 0.25, 0.8], size: [0.8, 0.3, 1.6], material: metal}
  - {type: box, name: cabinet_1, center: [23.77, 5.15, 1.52], size: [0.8, 0.3, 1.6], material: metal}
  - {type: box, name: cabinet_2, center: [28.338, 0.25, 1.52], size: [0.8, 0.3, 1.6], material: metal}
