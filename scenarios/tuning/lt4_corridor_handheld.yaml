# LT4 (long tuning run): hand-held down the office corridor and back, twice, at 1.2 m/s with gait sway,
# the radar held at 1.1 m and yawed 20 deg left, a barometer; about 64 m
name: lt4_corridor_handheld
description: "LT4 (long tuning): hand-held at 1.1 m, four 16 m lengths of the corridor at 1.2 m/s, gait sway, barometer, about 64 m"
scene: ../../scenes/office_corridor.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 44
rig:
  # Held in the hand: radar 10 cm ahead and 5 cm above the body origin, looking 20 deg left of the walk.
  T_body_radar: {translation: [0.1, 0.0, 0.05], rotation_xyzw: [0, 0, 0.173648178, 0.984807753]}
  T_body_imu: {translation: [0.0, 0.0, 0.0], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 1.2]
  start_yaw_deg: 0
  height: 1.1
  speed: 1.2
  turn_rate_deg: 60
  segments:
    - {type: straight, length: 16.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 16.0}
    - {type: turn, angle_deg: -180}
    - {type: straight, length: 16.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 16.0}
    - {type: pause, duration: 2.0}
  vibration: {roll_pitch_deg: 1.5, z: 0.02, frequency: 1.9}
baro: {}
