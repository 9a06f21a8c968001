# LT7 (long tuning run): loops of the lab at 1.1 m/s with a stop after every half loop (0.8 m/s^2 starts
# and stops). With LT6 the tuning set's fast, stop-and-go motion (added in session 21). About 54 m.
name: lt7_lab_fast_loops
description: "LT7 (long tuning): four and a half loops of the lab at 1.1 m/s, a stop after every half loop (0.8 m/s^2), about 54 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 47
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.8, 1.6]
  start_yaw_deg: 0
  height: 0.5
  speed: 1.1
  max_accel: 0.8
  turn_rate_deg: 45
  segments:
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
    - {type: straight, length: 2.2}
    - {type: arc, radius: 1.2, angle_deg: 180}
    - {type: pause, duration: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
