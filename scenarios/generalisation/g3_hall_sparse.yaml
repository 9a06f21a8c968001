# G3 (generalisation set): one 42 m lap of a bare hall, then a full turn in place: few points to register
name: g3_hall_sparse
description: "G3: sparse 20 x 15 m hall, a 42 m lap at 0.6 m/s with 1.5 m arcs, a turn in place, no barometer"
scene: ../../scenes/generalisation/sparse_hall.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 33
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 3.0]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.6
  turn_rate_deg: 25
  segments:
    - {type: straight, length: 10.5}
    - {type: arc, radius: 1.5, angle_deg: 90}
    - {type: straight, length: 6.0}
    - {type: arc, radius: 1.5, angle_deg: 90}
    - {type: straight, length: 10.5}
    - {type: arc, radius: 1.5, angle_deg: 90}
    - {type: straight, length: 6.0}
    - {type: arc, radius: 1.5, angle_deg: 90}
    - {type: pause, duration: 1.0}
    - {type: turn, angle_deg: -360}
    - {type: pause, duration: 2.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
