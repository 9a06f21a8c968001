# G1 (generalisation set, never tuned on): warehouse aisles at 1.2 m/s, 0.8 m arcs round the rack ends, 81 m
name: g1_warehouse_fast
description: "G1: warehouse, three 24 m aisles at 1.2 m/s joined by 0.8 m arcs, 81 m, no barometer"
scene: ../../scenes/generalisation/warehouse_aisles.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 31
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 5.25]
  start_yaw_deg: 0
  height: 0.5
  speed: 1.2
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 24}
    - {type: arc, radius: 0.8, angle_deg: 90}
    - {type: straight, length: 1.9}
    - {type: arc, radius: 0.8, angle_deg: 90}
    - {type: straight, length: 24}
    - {type: arc, radius: 0.8, angle_deg: -90}
    - {type: straight, length: 1.9}
    - {type: arc, radius: 0.8, angle_deg: -90}
    - {type: straight, length: 24}
  vibration: {roll_pitch_deg: 0.3, z: 0.002, frequency: 3.0}
