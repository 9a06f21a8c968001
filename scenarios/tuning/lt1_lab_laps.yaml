# LT1 (long tuning run): six laps of the lab's rounded rectangle at 0.7 m/s, three anticlockwise, a turn in
# place, three clockwise, about 72 m
name: lt1_lab_laps
description: "LT1 (long tuning): six laps of a rounded rectangle in the lab at 0.7 m/s, both ways, about 72 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 41
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.8, 1.6]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.7
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: turn, angle_deg: 180}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: -180}
    - {type: straight, length: 2.2}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
