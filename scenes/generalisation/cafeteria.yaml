# Cafeteria, 14 x 10 m, 3 m high: two rows of tables with metal chairs, a steel counter, a glass
# front, two pillars. Dense low clutter, thin legs, a mirror-like front: ghost-rich.
# Written by make_scenes.py (edit that, not this).
name: cafeteria
description: "14 x 10 m cafeteria: two rows of tables and chairs, a counter, glass front"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  drywall: {reflectivity: 0.02, specular: 0.2, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  glass: {reflectivity: 0.01, specular: 0.35, roughness_deg: 2, roughness_mm: 0.02, scatterers_per_m2: 0.3, scatterer_rcs_dbsm: -14}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  plastic: {reflectivity: 0.05, specular: 0.1, roughness_deg: 10, roughness_mm: 0.2, scatterers_per_m2: 1.0, scatterer_rcs_dbsm: -10}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 3}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [14, 0], height: 3, material: glass}
  - {type: wall, name: wall_east, from: [14, 0], to: [14, 10], height: 3, material: drywall}
  - {type: wall, name: wall_north, from: [14, 10], to: [0, 10], height: 3, material: concrete}
  - {type: wall, name: wall_west, from: [0, 10], to: [0, 0], height: 3, material: drywall}
  - {type: box, name: table_0_0, center: [2.5, 3, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_0, file: ../meshes/chair.obj, position: [2.574, 2.35, 0], yaw_deg: 4.617, material: metal}
  - {type: mesh, name: chair_1, file: ../meshes/chair.obj, position: [2.33, 3.65, 0], yaw_deg: 176.18, material: metal}
  - {type: box, name: table_0_1, center: [5.5, 3, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_2, file: ../meshes/chair.obj, position: [5.46, 2.35, 0], yaw_deg: -11.265, material: metal}
  - {type: box, name: table_0_2, center: [8.5, 3, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_3, file: ../meshes/chair.obj, position: [8.32, 2.35, 0], yaw_deg: 1.945, material: metal}
  - {type: mesh, name: chair_4, file: ../meshes/chair.obj, position: [8.541, 3.65, 0], yaw_deg: 194.232, material: metal}
  - {type: box, name: table_0_3, center: [11.5, 3, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_5, file: ../meshes/chair.obj, position: [11.204, 2.35, 0], yaw_deg: -16.577, material: metal}
  - {type: mesh, name: chair_6, file: ../meshes/chair.obj, position: [11.766, 3.65, 0], yaw_deg: 199.004, material: metal}
  - {type: box, name: table_1_0, center: [2.5, 6.2, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_7, file: ../meshes/chair.obj, position: [2.447, 5.55, 0], yaw_deg: 13.444, material: metal}
  - {type: mesh, name: chair_8, file: ../meshes/chair.obj, position: [2.228, 6.85, 0], yaw_deg: 164.668, material: metal}
  - {type: box, name: table_1_1, center: [5.5, 6.2, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_9, file: ../meshes/chair.obj, position: [5.292, 5.55, 0], yaw_deg: 12.281, material: metal}
  - {type: box, name: table_1_2, center: [8.5, 6.2, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_10, file: ../meshes/chair.obj, position: [8.371, 5.55, 0], yaw_deg: 2.129, material: metal}
  - {type: mesh, name: chair_11, file: ../meshes/chair.obj, position: [8.475, 6.85, 0], yaw_deg: 194.874, material: metal}
  - {type: box, name: table_1_3, center: [11.5, 6.2, 0.37], size: [1.2, 0.8, 0.74], material: wood}
  - {type: mesh, name: chair_12, file: ../meshes/chair.obj, position: [11.766, 5.55, 0], yaw_deg: 11.31, material: metal}
  - {type: mesh, name: chair_13, file: ../meshes/chair.obj, position: [11.4, 6.85, 0], yaw_deg: 194.829, material: metal}
  - {type: box, name: counter, center: [7, 9.2, 0.55], size: [8, 0.8, 1.1], material: metal}
  - {type: box, name: fridge, center: [12.8, 9.6, 1], size: [1, 0.7, 2], material: metal}
  - {type: box, name: pillar_0, center: [0.6, 9, 1.5], size: [0.4, 0.4, 3], material: concrete}
  - {type: box, name: pillar_1, center: [13.4, 0.6, 1.5], size: [0.4, 0.4, 3], material: concrete}
  - {type: cylinder, name: bin, center: [0.4, 0.4], radius: 0.2, z: [0, 0.7], segments: 12, material: plastic}
