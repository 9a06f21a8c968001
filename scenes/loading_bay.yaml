# Loading bay, 26 x 12 m, 5 m high: bare concrete walls, two roller doors, four columns, a few pallets and a
# loading dock's edge. Sparse like the generalisation set's hall and garage, but its own layout: a floor layer
# that returns through the UART budget (few stronger returns compete), which no other tuning scene has.
# For scenarios/tuning/lt8_loading_bay_loops.yaml.
name: loading_bay
description: "26 x 12 m loading bay, 5 m high: bare walls, roller doors, columns, a few pallets"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: concrete, z: 5}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [26, 0], height: 5, material: concrete}
  - {type: wall, name: wall_east, from: [26, 0], to: [26, 12], height: 5, material: concrete}
  - {type: wall, name: wall_north, from: [26, 12], to: [0, 12], height: 5, material: concrete}
  - {type: wall, name: wall_west, from: [0, 12], to: [0, 0], height: 5, material: concrete}
  - {type: box, name: roller_door_1, center: [8, 11.95, 2.0], size: [3.5, 0.1, 4.0], material: metal}
  - {type: box, name: roller_door_2, center: [18, 11.95, 2.0], size: [3.5, 0.1, 4.0], material: metal}
  - {type: box, name: column_1, center: [7, 4, 2.5], size: [0.4, 0.4, 5], material: concrete}
  - {type: box, name: column_2, center: [13, 4, 2.5], size: [0.4, 0.4, 5], material: concrete}
  - {type: box, name: column_3, center: [19, 4, 2.5], size: [0.4, 0.4, 5], material: concrete}
  - {type: box, name: column_4, center: [13, 8, 2.5], size: [0.4, 0.4, 5], material: concrete}
  - {type: box, name: pallet_1, center: [2.5, 10.5, 0.07], size: [1.2, 0.8, 0.14], material: wood}
  - {type: box, name: pallet_stack, center: [23.5, 10.2, 0.6], size: [1.2, 1.0, 1.2], material: wood}
  - {type: box, name: dock_edge, center: [25.6, 3, 0.6], size: [0.8, 4, 1.2], material: concrete}
  - {type: box, name: bollard, center: [1.0, 1.0, 0.5], size: [0.2, 0.2, 1.0], material: metal}
