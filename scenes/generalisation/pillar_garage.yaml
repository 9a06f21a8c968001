# Underground garage, 32 x 24 m, 2.6 m high: two rows of square pillars, cars parked nose-in along
# both walls and in a double row in the middle, two driving lanes. Pillars repeat every 5 m.
# Written by make_scenes.py (edit that, not this).
name: pillar_garage
description: "32 x 24 m underground garage: concrete pillars, parked cars, 2.6 m ceiling"
materials:
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
floor: {material: floor, z: 0.0}
ceiling: {material: concrete, z: 2.6}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [32, 0], height: 2.6, material: concrete}
  - {type: wall, name: wall_east, from: [32, 0], to: [32, 24], height: 2.6, material: concrete}
  - {type: wall, name: wall_north, from: [32, 24], to: [0, 24], height: 2.6, material: concrete}
  - {type: wall, name: wall_west, from: [0, 24], to: [0, 0], height: 2.6, material: concrete}
  - {type: box, name: pillar_s0, center: [3, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_s1, center: [8, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_s2, center: [13, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_s3, center: [18, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_s4, center: [23, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_s5, center: [28, 4.9, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n0, center: [3, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n1, center: [8, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n2, center: [13, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n3, center: [18, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n4, center: [23, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: pillar_n5, center: [28, 19.1, 1.3], size: [0.6, 0.6, 2.6], material: concrete}
  - {type: box, name: car_0, center: [1.991, 2.19, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 1.821, material: metal}
  - {type: box, name: car_1, center: [4.553, 2.231, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -0.994, material: metal}
  - {type: box, name: car_2, center: [7.199, 2.484, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 1.412, material: metal}
  - {type: box, name: car_3, center: [9.898, 2.172, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.176, material: metal}
  - {type: box, name: car_4, center: [12.315, 2.299, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.891, material: metal}
  - {type: box, name: car_5, center: [15.101, 2.437, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -0.086, material: metal}
  - {type: box, name: car_6, center: [17.713, 2.359, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.712, material: metal}
  - {type: box, name: car_7, center: [20.305, 2.342, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.808, material: metal}
  - {type: box, name: car_8, center: [22.749, 2.145, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.587, material: metal}
  - {type: box, name: car_9, center: [25.268, 2.116, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.085, material: metal}
  - {type: box, name: car_10, center: [27.939, 2.355, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.456, material: metal}
  - {type: box, name: car_11, center: [1.977, 21.722, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.771, material: metal}
  - {type: box, name: car_12, center: [4.726, 21.69, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 1.462, material: metal}
  - {type: box, name: car_13, center: [7.118, 21.779, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 1.03, material: metal}
  - {type: box, name: car_14, center: [20.274, 21.714, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -0.393, material: metal}
  - {type: box, name: car_15, center: [25.522, 21.9, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.644, material: metal}
  - {type: box, name: car_16, center: [7.128, 10.006, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.048, material: metal}
  - {type: box, name: car_17, center: [9.659, 9.803, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -0.355, material: metal}
  - {type: box, name: car_18, center: [12.316, 9.858, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.982, material: metal}
  - {type: box, name: car_19, center: [15.148, 10.117, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.686, material: metal}
  - {type: box, name: car_20, center: [17.736, 9.971, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.008, material: metal}
  - {type: box, name: car_21, center: [20.064, 10.107, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.277, material: metal}
  - {type: box, name: car_22, center: [22.93, 10.03, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.741, material: metal}
  - {type: box, name: car_23, center: [25.479, 10.051, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.263, material: metal}
  - {type: box, name: car_24, center: [28.005, 9.805, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.462, material: metal}
  - {type: box, name: car_25, center: [9.734, 13.829, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 0.147, material: metal}
  - {type: box, name: car_26, center: [12.317, 14.134, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -2.682, material: metal}
  - {type: box, name: car_27, center: [14.955, 13.871, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.821, material: metal}
  - {type: box, name: car_28, center: [20.255, 13.896, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: 2.284, material: metal}
  - {type: box, name: car_29, center: [22.935, 14.026, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -1.504, material: metal}
  - {type: box, name: car_30, center: [28.121, 14.102, 0.72], size: [1.8, 4.4, 1.45], yaw_deg: -2.772, material: metal}
  - {type: box, name: ramp_wall, center: [31.6, 12, 1.3], size: [0.3, 6, 2.6], material: concrete}
  - {type: box, name: stair_core, center: [1.2, 12, 1.3], size: [2.4, 3, 2.6], material: concrete}
  - {type: cylinder, name: drain_pipe, center: [31.8, 23.8], radius: 0.08, z: [0, 2.6], segments: 12, material: metal}
