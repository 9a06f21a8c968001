# Cluttered open-plan office, 10 x 8 m, 2.8 m high: metal filing cabinets, a glass partition, pillars,
# desks and chairs with thin legs, a whiteboard. Many strong reflectors and mirrors: ghost-rich.
name: cluttered_office
description: "10 x 8 m cluttered office: metal cabinets, glass, pillars, chairs with thin legs"
materials:
  drywall: {reflectivity: 0.02, specular: 0.15, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  glass: {reflectivity: 0.01, specular: 0.35, roughness_deg: 2, roughness_mm: 0.02, scatterers_per_m2: 0.3, scatterer_rcs_dbsm: -14}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
  plastic: {reflectivity: 0.05, specular: 0.1, roughness_deg: 10, roughness_mm: 0.2, scatterers_per_m2: 1.0, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 2.8}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [10, 0], height: 2.8, material: drywall}
  - {type: wall, name: wall_east, from: [10, 0], to: [10, 8], height: 2.8, material: concrete}
  - {type: wall, name: wall_north, from: [10, 8], to: [0, 8], height: 2.8, material: drywall}
  - {type: wall, name: wall_west, from: [0, 8], to: [0, 0], height: 2.8, material: concrete}
  - {type: wall, name: glass_partition, from: [4.5, 4.0], to: [4.5, 7.0], height: 2.2, material: glass}
  - {type: box, name: cabinet_1, center: [0.3, 2.0, 0.65], size: [0.6, 0.9, 1.3], material: metal}
  - {type: box, name: cabinet_2, center: [0.3, 3.0, 0.65], size: [0.6, 0.9, 1.3], material: metal}
  - {type: box, name: cabinet_3, center: [9.7, 6.5, 0.65], size: [0.6, 0.9, 1.3], material: metal}
  - {type: box, name: locker, center: [6.5, 7.7, 0.9], size: [1.2, 0.5, 1.8], material: metal}
  - {type: box, name: pillar_1, center: [3.5, 2.5, 1.4], size: [0.45, 0.45, 2.8], material: concrete}
  - {type: box, name: pillar_2, center: [7.0, 2.5, 1.4], size: [0.45, 0.45, 2.8], material: concrete}
  - {type: box, name: desk_1, center: [1.6, 6.6, 0.37], size: [1.4, 0.7, 0.74], material: wood}
  - {type: box, name: desk_2, center: [3.2, 6.6, 0.37], size: [1.4, 0.7, 0.74], material: wood}
  - {type: box, name: desk_3, center: [6.4, 5.0, 0.37], size: [1.4, 0.7, 0.74], yaw_deg: 90, material: wood}
  - {type: box, name: desk_4, center: [8.4, 0.6, 0.37], size: [1.4, 0.7, 0.74], material: wood}
  - {type: box, name: printer, center: [5.5, 0.4, 0.5], size: [0.6, 0.5, 1.0], material: plastic}
  - {type: box, name: whiteboard, center: [9.95, 3.5, 1.4], size: [0.05, 1.8, 1.2], material: plastic}
  - {type: cylinder, name: coat_stand, center: [0.4, 7.5], radius: 0.025, z: [0, 1.8], segments: 8, material: metal}
  - {type: cylinder, name: lamp_pole, center: [8.8, 7.4], radius: 0.02, z: [0, 1.6], segments: 8, material: metal}
  - {type: mesh, name: chair_1, file: meshes/chair.obj, position: [1.6, 5.9, 0], yaw_deg: 180, material: metal}
  - {type: mesh, name: chair_2, file: meshes/chair.obj, position: [3.2, 5.9, 0], yaw_deg: 160, material: metal}
  - {type: mesh, name: chair_3, file: meshes/chair.obj, position: [7.1, 5.0, 0], yaw_deg: 90, material: metal}
  - {type: mesh, name: chair_4, file: meshes/chair.obj, position: [8.4, 1.3, 0], yaw_deg: 0, material: metal}
  - {type: mesh, name: trolley, file: meshes/trolley.obj, position: [5.2, 3.2, 0], yaw_deg: 30, material: metal}
