# Basement service tunnel, 40 x 3 m, 2.3 m high: pipes and cable trays along both walls, electrical
# cabinets, doors, a pump. Narrow and long, strong metal returns close to the radar.
# Written by make_scenes.py (edit that, not this).
name: service_tunnel
description: "40 x 3 m basement service tunnel: pipes, cable trays, cabinets, 2.3 m ceiling"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
floor: {material: floor, z: 0.0}
ceiling: {material: concrete, z: 2.3}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [40, 0], height: 2.3, material: concrete}
  - {type: wall, name: wall_east, from: [40, 0], to: [40, 3], height: 2.3, material: concrete}
  - {type: wall, name: wall_north, from: [40, 3], to: [0, 3], height: 2.3, material: concrete}
  - {type: wall, name: wall_west, from: [0, 3], to: [0, 0], height: 2.3, material: concrete}
  - {type: box, name: pipe_0, center: [20, 0.25, 2], size: [39, 0.2, 0.2], material: metal}
  - {type: box, name: pipe_1, center: [20, 0.3, 1.7], size: [39, 0.12, 0.12], material: metal}
  - {type: box, name: pipe_2, center: [20, 2.75, 2.05], size: [39, 0.15, 0.15], material: metal}
  - {type: box, name: pipe_3, center: [20, 2.8, 0.4], size: [39, 0.1, 0.1], material: metal}
  - {type: box, name: tray_n, center: [20, 2.7, 1.6], size: [39, 0.4, 0.06], material: metal}
  - {type: box, name: cabinet_0, center: [3.266, 2.8, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: cabinet_1, center: [9.046, 0.2, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: cabinet_2, center: [15.345, 2.8, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: cabinet_3, center: [22.387, 0.2, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: cabinet_4, center: [28.591, 2.8, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: cabinet_5, center: [34.51, 0.2, 0.9], size: [0.8, 0.4, 1.8], material: metal}
  - {type: box, name: door_0, center: [10, 0.03, 1], size: [0.9, 0.06, 2], material: metal}
  - {type: box, name: door_1, center: [25, 2.97, 1], size: [0.9, 0.06, 2], material: metal}
  - {type: box, name: door_2, center: [37, 0.03, 1], size: [0.9, 0.06, 2], material: metal}
  - {type: cylinder, name: pump, center: [32, 2.5], radius: 0.3, z: [0, 0.9], segments: 12, material: metal}
  - {type: box, name: end_grille, center: [39.95, 1.5, 1.2], size: [0.1, 2, 1.8], material: metal}
