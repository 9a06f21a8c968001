# Training data for the learned motion model (mixed, fast): never scored; its own seed and motion.
name: train_5
description: "Motion-model training run: mixed, fast"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2068
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 261
  height: 0.5
  speed: 0.5
  turn_rate_deg: 18
  segments:
    - {type: turn, angle_deg: 90}
    - {type: turn, angle_deg: 135}
    - {type: straight, length: 2.61, speed: 0.71}
    - {type: straight, length: 2.25, speed: 0.61}
    - {type: arc, radius: 2.61, angle_deg: 37, speed: 0.7}
    - {type: turn, angle_deg: -90}
    - {type: arc, radius: 0.73, angle_deg: 130, speed: 0.32}
    - {type: straight, length: 0.8, speed: 0.31}
    - {type: pause, duration: 1.48}
    - {type: arc, radius: 0.54, angle_deg: 93, speed: 0.39}
    - {type: pause, duration: 1.26}
    - {type: arc, radius: 1.73, angle_deg: 132, speed: 0.69}
    - {type: straight, length: 0.93, speed: 0.51}
    - {type: straight, length: 1.66, speed: 0.34}
    - {type: pause, duration: 0.73}
    - {type: straight, length: 1.28, speed: 0.43}
    - {type: arc, radius: 2.86, angle_deg: 187, speed: 0.73}
    - {type: straight, length: 2.94, speed: 0.66}
    - {type: turn, angle_deg: 45}
    - {type: turn, angle_deg: 135}
    - {type: arc, radius: 1.4, angle_deg: 162, speed: 0.33}
    - {type: straight, length: 0.78, speed: 0.37}
    - {type: straight, length: 2.64, speed: 0.3}
    - {type: arc, radius: 1.35, angle_deg: 52, speed: 0.52}
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 1.02, speed: 0.43}
    - {type: arc, radius: 2.47, angle_deg: 192, speed: 0.27}
    - {type: turn, angle_deg: -135}
    - {type: arc, radius: 1.09, angle_deg: 130, speed: 0.48}
    - {type: arc, radius: 2.36, angle_deg: -74, speed: 0.28}
    - {type: straight, length: 1.76, speed: 0.6}
    - {type: straight, length: 2.01, speed: 0.45}
    - {type: arc, radius: 1.14, angle_deg: 83, speed: 0.46}
    - {type: arc, radius: 0.94, angle_deg: 156, speed: 0.53}
    - {type: straight, length: 0.59, speed: 0.79}
    - {type: straight, length: 1.66, speed: 0.3}
    - {type: straight, length: 0.92, speed: 0.33}
    - {type: straight, length: 1.26, speed: 0.53}
    - {type: arc, radius: 1.74, angle_deg: 161, speed: 0.54}
    - {type: arc, radius: 1.52, angle_deg: 97, speed: 0.38}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
