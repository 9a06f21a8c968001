# LT6 (long tuning run): the office corridor at 1.2 m/s with hard starts and stops (0.8 m/s^2), turns in
# place at the ends. With LT7 the tuning set's fast, stop-and-go motion (added in session 21: every other tuning
# run keeps to 0.4-0.8 m/s). It found the learned model's velocity clamp losing the velocity state: milli-rio ran
# 0.7 m past the first stop (66 cm ATE over its four seeds, 8 cm with the fix). About 54 m.
name: lt6_corridor_stop_and_go
description: "LT6 (long tuning): office corridor at 1.2 m/s, hard starts and stops (0.8 m/s^2), turns in place, about 54 m"
scene: ../../scenes/office_corridor.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 46
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [1.5, 1.2]
  start_yaw_deg: 0
  height: 0.5
  speed: 1.2
  max_accel: 0.8
  turn_rate_deg: 45
  segments:
    - {type: straight, length: 6.0}
    - {type: pause, duration: 1.5}
    - {type: straight, length: 10.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 8.0}
    - {type: pause, duration: 1.5}
    - {type: straight, length: 8.0}
    - {type: turn, angle_deg: -180}
    - {type: straight, length: 16.0}
    - {type: pause, duration: 1.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 6.0}
    - {type: pause, duration: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
