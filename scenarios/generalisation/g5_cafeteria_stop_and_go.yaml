# G5 (generalisation set): stop-and-go between cafeteria tables with an IMU three times noisier, 41 m
name: g5_cafeteria_stop_and_go
description: "G5: cafeteria, serpentine stop-and-go at 0.8 m/s (four 2 s stops), IMU 3x noisier, 41 m, no barometer"
scene: ../../scenes/generalisation/cafeteria.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 35
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 1.2]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.8
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 3.0}
    - {type: pause, duration: 2.0}
    - {type: straight, length: 4.0}
    - {type: pause, duration: 2.0}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 1.7, angle_deg: 180}
    - {type: straight, length: 3.0}
    - {type: pause, duration: 2.0}
    - {type: straight, length: 4.0}
    - {type: pause, duration: 2.0}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 1.675, angle_deg: -180}
    - {type: straight, length: 10.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
imu:
  gyroscope_noise_density: 1.5e-3
  gyroscope_random_walk: 1.2e-4
  accelerometer_noise_density: 1.2e-2
  accelerometer_random_walk: 1.8e-2
