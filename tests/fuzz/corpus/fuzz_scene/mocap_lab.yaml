# Motion-capture lab, 8 x 6 m, 3 m high: concrete walls and floor, tables, a metal cabinet and trolley,
# camera tripods with thin metal legs, chairs. Surfaces are two-sided; ids follow the order below.
name: mocap_lab
description: "8 x 6 m motion-capture lab with furniture and a few metal objects"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  drywall: {reflectivity: 0.02, specular: 0.15, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  fabric: {reflectivity: 0.05, specular: 0.1, roughness_deg: 30, roughness_mm: 1.0, scatterers_per_m2: 0.5, scatterer_rcs_dbsm: -14}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 3.0}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [8, 0], height: 3.0, material: concrete}
  - {type: wall, name: wall_east, from: [8, 0], to: [8, 6], height: 3.0, material: concrete}
  - {type: wall, name: wall_north, from: [8, 6], to: [0, 6], height: 3.0, material: concrete}
  - {type: wall, name: wall_west, from: [0, 6], to: [0, 0], height: 3.0, material: concrete}
  - {type: box, name: door_frame, center: [3.0, 5.95, 1.05], size: [1.0, 0.1, 2.1], material: metal}
  - {type: box, name: table_1, center: [1.2, 4.9, 0.375], size: [1.6, 0.8, 0.75], material: wood}
  - {type: box, name: table_2, center: [6.6, 4.9, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 10, material: wood}
  - {type: box, name: metal_cabinet, center: [7.6, 2.8, 0.95], size: [0.5, 1.0, 1.9], material: metal}
  - {type: box, name: server_rack, center: [0.4, 1.0, 1.0], size: [0.6, 0.8, 2.0], material: metal}
  - {type: box, name: crate, center: [4.2, 0.45, 0.3], size: [0.6, 0.6, 0.6], yaw_deg: 25, material: wood}
  - {type: box, name: sofa, center: [4.8, 5.5, 0.4], size: [1.8, 0.8, 0.8], material: fabric}
  - {type: cylinder, name: tripod_1, center: [0.6, 0.6], radius: 0.03, z: [0, 2.2], segments: 8, material: metal}
  - {type: cylinder, name: tripod_2, center: [7.4, 0.6], radius: 0.03, z: [0, 2.2], segments: 8, material: metal}
  - {type: cylinder, name: tripod_3, center: [7.4, 5.4], radius: 0.03, z: [0, 2.2], segments: 8, material: metal}
  - {type: cylinder, name: tripod_4, center: [0.6, 5.4], radius: 0.03, z: [0, 2.2], segments: 8, material: metal}
  - {type: cylinder, name: bin, center: [2.2, 0.35], radius: 0.18, z: [0, 0.6], segments: 16, material: metal}
  - {type: mesh, name: chair_1, file: meshes/chair.obj, position: [1.2, 4.2, 0], yaw_deg: 180, material: metal}
  - {type: mesh, name: chair_2, file: meshes/chair.obj, position: [6.4, 4.2, 0], yaw_deg: 170, material: metal}
  - {type: mesh, name: trolley, file: meshes/trolley.obj, position: [5.8, 0.6, 0], yaw_deg: 0, material: metal}
