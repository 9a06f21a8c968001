# Hall of the real handheld bag's size (../shared/data/real: a loop of about 3.5 x 2.5 m, returns out to 19 m,
# median range 4.3 m): 14 x 9 m, 3.2 m high, concrete walls, a drywall ceiling, furniture along the walls,
# two pillars, metal radiators under the windows. For scenarios/realism/r1_bag_handheld.yaml.
name: handheld_hall
description: "14 x 9 m hall, 3.2 m high: furniture along the walls, two pillars, radiators"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  drywall: {reflectivity: 0.02, specular: 0.15, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  glass: {reflectivity: 0.05, specular: 0.7, roughness_deg: 2, roughness_mm: 0.02, scatterers_per_m2: 0.3, scatterer_rcs_dbsm: -14}
  fabric: {reflectivity: 0.05, specular: 0.1, roughness_deg: 30, roughness_mm: 1.0, scatterers_per_m2: 0.5, scatterer_rcs_dbsm: -14}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 3.2}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [14, 0], height: 3.2, material: concrete}
  - {type: wall, name: wall_east, from: [14, 0], to: [14, 9], height: 3.2, material: concrete}
  - {type: wall, name: wall_north, from: [14, 9], to: [0, 9], height: 3.2, material: glass}
  - {type: wall, name: wall_west, from: [0, 9], to: [0, 0], height: 3.2, material: concrete}
  - {type: box, name: door_frame, center: [0.05, 2.0, 1.05], size: [0.1, 1.0, 2.1], material: metal}
  - {type: box, name: radiator_1, center: [3.0, 8.9, 0.45], size: [1.6, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_2, center: [7.0, 8.9, 0.45], size: [1.6, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_3, center: [11.0, 8.9, 0.45], size: [1.6, 0.1, 0.6], material: metal}
  - {type: box, name: pillar_1, center: [4.0, 4.5, 1.6], size: [0.4, 0.4, 3.2], material: concrete}
  - {type: box, name: pillar_2, center: [10.0, 4.5, 1.6], size: [0.4, 0.4, 3.2], material: concrete}
  - {type: box, name: table_1, center: [2.0, 7.6, 0.375], size: [1.6, 0.8, 0.75], material: wood}
  - {type: box, name: table_2, center: [6.5, 7.6, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 5, material: wood}
  - {type: box, name: table_3, center: [12.0, 7.4, 0.375], size: [1.6, 0.8, 0.75], material: wood}
  - {type: box, name: shelf_1, center: [13.7, 2.5, 1.0], size: [0.5, 2.0, 2.0], material: metal}
  - {type: box, name: shelf_2, center: [13.7, 6.0, 1.0], size: [0.5, 1.6, 2.0], material: wood}
  - {type: box, name: cabinet_1, center: [1.5, 0.3, 0.95], size: [1.0, 0.5, 1.9], material: metal}
  - {type: box, name: cabinet_2, center: [8.5, 0.3, 0.6], size: [1.8, 0.5, 1.2], material: wood}
  - {type: box, name: crate, center: [11.5, 1.0, 0.3], size: [0.6, 0.6, 0.6], yaw_deg: 20, material: wood}
  - {type: box, name: sofa, center: [0.5, 5.5, 0.4], size: [0.8, 1.8, 0.8], material: fabric}
  - {type: cylinder, name: bin, center: [5.5, 0.4], radius: 0.18, z: [0, 0.6], segments: 16, material: metal}
  - {type: cylinder, name: lamp, center: [9.0, 8.0], radius: 0.03, z: [0, 1.8], segments: 8, material: metal}
  - {type: mesh, name: chair_1, file: meshes/chair.obj, position: [2.0, 6.9, 0], yaw_deg: 180, material: metal}
  - {type: mesh, name: chair_2, file: meshes/chair.obj, position: [6.5, 6.9, 0], yaw_deg: 175, material: metal}
  - {type: mesh, name: chair_3, file: meshes/chair.obj, position: [12.0, 6.7, 0], yaw_deg: 185, material: metal}
  - {type: mesh, name: trolley, file: meshes/trolley.obj, position: [12.5, 3.5, 0], yaw_deg: 90, material: metal}
