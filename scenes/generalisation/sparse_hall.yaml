# Sparse hall, 20 x 15 m, 6 m high: smooth walls, a stage, two benches, a basket post and a
# cabinet. Few scatterers within range: the association leaves the matcher little.
# Written by make_scenes.py (edit that, not this).
name: sparse_hall
description: "20 x 15 m sports hall: bare walls, a few objects, 6 m ceiling"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: concrete, z: 6}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [20, 0], height: 6, material: concrete}
  - {type: wall, name: wall_east, from: [20, 0], to: [20, 15], height: 6, material: concrete}
  - {type: wall, name: wall_north, from: [20, 15], to: [0, 15], height: 6, material: concrete}
  - {type: wall, name: wall_west, from: [0, 15], to: [0, 0], height: 6, material: concrete}
  - {type: box, name: stage, center: [10, 14, 0.4], size: [6, 2, 0.8], material: wood}
  - {type: box, name: bench_w, center: [0.4, 5, 0.22], size: [0.4, 3, 0.45], material: wood}
  - {type: box, name: bench_e, center: [19.6, 9, 0.22], size: [0.4, 3, 0.45], material: wood}
  - {type: cylinder, name: basket_post, center: [5.5, 7.5], radius: 0.06, z: [0, 3.05], segments: 12, material: metal}
  - {type: box, name: cabinet, center: [17, 0.35, 1], size: [1.2, 0.6, 2], material: metal}
  - {type: box, name: door, center: [19.97, 3, 1.05], size: [0.06, 1.8, 2.1], material: metal}
