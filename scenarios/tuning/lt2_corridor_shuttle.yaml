# LT2 (long tuning run): four lengths of the office corridor at 0.8 m/s with a turn in place at each end,
# about 68 m
name: lt2_corridor_shuttle
description: "LT2 (long tuning): four 17 m lengths of the office corridor at 0.8 m/s, turns in place, about 68 m"
scene: ../../scenes/office_corridor.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 42
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [1.5, 1.2]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.8
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 17.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 17.0}
    - {type: turn, angle_deg: -180}
    - {type: straight, length: 17.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 17.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
