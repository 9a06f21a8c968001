# LT5 (long tuning run): over an 8% hump and back, twice. The tuning set's only climb (the generalisation set
# has a garage ramp in another scene): what the floor's grade is chosen on.
name: lt5_ramp_hump
description: "LT5 (long tuning): over an 8% hump in a 30 m corridor and back, twice, at 0.7 m/s, about 100 m"
scene: ../../scenes/ramp_corridor.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 45
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 1.5]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.7
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 4.0}
    - {type: straight, length: 8.0, grade: 0.08}
    - {type: straight, length: 4.0}
    - {type: straight, length: 8.0, grade: -0.08}
    - {type: straight, length: 2.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 2.0}
    - {type: straight, length: 8.0, grade: 0.08}
    - {type: straight, length: 4.0}
    - {type: straight, length: 8.0, grade: -0.08}
    - {type: straight, length: 4.0}
    - {type: turn, angle_deg: -180}
    - {type: straight, length: 4.0}
    - {type: straight, length: 8.0, grade: 0.08}
    - {type: straight, length: 4.0}
    - {type: straight, length: 8.0, grade: -0.08}
    - {type: straight, length: 2.0}
    - {type: pause, duration: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
