# A service corridor over a hump, 30 x 3 m, 3 m high: level for 6 m, up 8 m at 8% (0.64 m), level 4 m on
# top, down 8 m at 8%, level 4 m. Drywall and concrete, door frames and radiators along the walls. The
# tuning set's ramp (scenarios/tuning/lt5_ramp_hump.yaml); the generalisation set's is another scene.
name: ramp_corridor
description: "30 x 3 m corridor over an 8% hump (up 8 m, 4 m on top, down 8 m), door frames, radiators"
materials:
  drywall: {reflectivity: 0.02, specular: 0.2, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 3.0}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [30, 0], height: 3.0, material: drywall}
  - {type: wall, name: wall_east, from: [30, 0], to: [30, 3], height: 3.0, material: concrete}
  - {type: wall, name: wall_north, from: [30, 3], to: [0, 3], height: 3.0, material: drywall}
  - {type: wall, name: wall_west, from: [0, 3], to: [0, 0], height: 3.0, material: concrete}
  - {type: mesh, name: ramp_up, file: meshes/ramp_8pct_up.obj, position: [6, 0, 0], yaw_deg: 0, material: floor}
  - {type: box, name: hump_top, center: [16, 1.5, 0.32], size: [4, 3, 0.64], material: floor}
  - {type: mesh, name: ramp_down, file: meshes/ramp_8pct_down.obj, position: [18, 0, 0], yaw_deg: 0, material: floor}
  - {type: box, name: door_frame_0, center: [3, 0.05, 1.0], size: [1.0, 0.1, 2.0], material: metal}
  - {type: box, name: door_frame_1, center: [11, 2.95, 1.3], size: [1.0, 0.1, 2.0], material: metal}
  - {type: box, name: door_frame_2, center: [22, 0.05, 1.3], size: [1.0, 0.1, 2.0], material: metal}
  - {type: box, name: radiator_0, center: [8, 2.9, 0.9], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_1, center: [16, 0.1, 1.2], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_2, center: [27, 2.9, 0.5], size: [1.2, 0.1, 0.6], material: metal}
  - {type: cylinder, name: pipe, center: [28.5, 0.3], radius: 0.08, z: [0, 3], segments: 12, material: metal}
