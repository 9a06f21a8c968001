# Office floor, 36 x 20 m, 2.8 m high: a 2.2 m wide corridor runs round a core of rooms (a 103 m
# loop at its centre line), doors on both sides, radiators, pillars, a water cooler, a printer.
# Written by make_scenes.py (edit that, not this).
name: office_floor_ring
description: "36 x 20 m office floor: a 2.2 m ring corridor around a core of rooms"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  drywall: {reflectivity: 0.02, specular: 0.2, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  plastic: {reflectivity: 0.05, specular: 0.1, roughness_deg: 10, roughness_mm: 0.2, scatterers_per_m2: 1.0, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 2.8}
objects:
  - {type: wall, name: outer_south, from: [0, 0], to: [36, 0], height: 2.8, material: drywall}
  - {type: wall, name: outer_east, from: [36, 0], to: [36, 20], height: 2.8, material: drywall}
  - {type: wall, name: outer_north, from: [36, 20], to: [0, 20], height: 2.8, material: drywall}
  - {type: wall, name: outer_west, from: [0, 20], to: [0, 0], height: 2.8, material: drywall}
  - {type: wall, name: core_south, from: [2.2, 2.2], to: [33.8, 2.2], height: 2.8, material: drywall}
  - {type: wall, name: core_east, from: [33.8, 2.2], to: [33.8, 17.8], height: 2.8, material: drywall}
  - {type: wall, name: core_north, from: [33.8, 17.8], to: [2.2, 17.8], height: 2.8, material: drywall}
  - {type: wall, name: core_west, from: [2.2, 17.8], to: [2.2, 2.2], height: 2.8, material: drywall}
  - {type: box, name: door_0, center: [4.288, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_1, center: [6.792, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_2, center: [3.926, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_3, center: [6.481, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_4, center: [9.106, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_5, center: [11.647, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_6, center: [9.196, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_7, center: [11.787, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_8, center: [13.555, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_9, center: [16.643, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_10, center: [13.556, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_11, center: [16.485, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_12, center: [18.834, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_13, center: [21.604, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_14, center: [19.279, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_15, center: [21.406, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_16, center: [23.866, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_17, center: [26.954, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_18, center: [24.484, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_19, center: [26.397, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_20, center: [29.274, 0.03, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_21, center: [31.941, 2.23, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_22, center: [28.878, 19.97, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_23, center: [31.144, 17.77, 1.05], size: [0.95, 0.06, 2.1], material: metal}
  - {type: box, name: door_24, center: [0.03, 6, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_25, center: [2.23, 8, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_26, center: [35.97, 6, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_27, center: [33.77, 8, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_28, center: [0.03, 13, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_29, center: [2.23, 15, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_30, center: [35.97, 13, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: door_31, center: [33.77, 15, 1.05], size: [0.06, 0.95, 2.1], material: metal}
  - {type: box, name: radiator_0, center: [9, 0.07, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_1, center: [21, 0.07, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_2, center: [15, 19.93, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_3, center: [27, 19.93, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: pillar_0, center: [12, 2, 1.4], size: [0.4, 0.4, 2.8], material: concrete}
  - {type: box, name: pillar_1, center: [24, 18, 1.4], size: [0.4, 0.4, 2.8], material: concrete}
  - {type: box, name: pillar_2, center: [2, 10, 1.4], size: [0.4, 0.4, 2.8], material: concrete}
  - {type: cylinder, name: water_cooler, center: [35.7, 1.5], radius: 0.16, z: [0, 1.3], segments: 12, material: plastic}
  - {type: box, name: printer, center: [0.35, 17, 0.5], size: [0.6, 0.6, 1], material: plastic}
  - {type: cylinder, name: extinguisher, center: [18, 19.85], radius: 0.08, z: [0.2, 0.8], segments: 12, material: metal}
