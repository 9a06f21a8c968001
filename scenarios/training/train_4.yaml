# Training data for the learned motion model (mixed, pauses): never scored; its own seed and motion.
name: train_4
description: "Motion-model training run: mixed, pauses"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2051
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 270
  height: 0.5
  speed: 0.5
  turn_rate_deg: 18
  segments:
    - {type: turn, angle_deg: 135}
    - {type: turn, angle_deg: 45}
    - {type: straight, length: 1.69, speed: 0.43}
    - {type: turn, angle_deg: -45}
    - {type: arc, radius: 1.76, angle_deg: -184, speed: 0.57}
    - {type: straight, length: 0.65, speed: 0.55}
    - {type: straight, length: 0.5, speed: 0.56}
    - {type: turn, angle_deg: -90}
    - {type: arc, radius: 0.65, angle_deg: 53, speed: 0.67}
    - {type: arc, radius: 1.57, angle_deg: -70, speed: 0.39}
    - {type: arc, radius: 2.43, angle_deg: -54, speed: 0.5}
    - {type: arc, radius: 1.13, angle_deg: -117, speed: 0.59}
    - {type: straight, length: 2.09, speed: 0.44}
    - {type: straight, length: 1.59, speed: 0.53}
    - {type: straight, length: 1.58, speed: 0.28}
    - {type: turn, angle_deg: -135}
    - {type: turn, angle_deg: 135}
    - {type: arc, radius: 2.24, angle_deg: 175, speed: 0.43}
    - {type: arc, radius: 0.51, angle_deg: 23, speed: 0.32}
    - {type: straight, length: 2.07, speed: 0.8}
    - {type: straight, length: 2.51, speed: 0.53}
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 2.06, speed: 0.5}
    - {type: arc, radius: 1.54, angle_deg: -97, speed: 0.49}
    - {type: straight, length: 2.78, speed: 0.57}
    - {type: straight, length: 0.52, speed: 0.27}
    - {type: arc, radius: 2.62, angle_deg: -62, speed: 0.31}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 1.25, speed: 0.43}
    - {type: straight, length: 2.96, speed: 0.3}
    - {type: straight, length: 2.47, speed: 0.43}
    - {type: straight, length: 0.71, speed: 0.47}
    - {type: pause, duration: 0.87}
    - {type: turn, angle_deg: -45}
    - {type: straight, length: 2.72, speed: 0.43}
    - {type: straight, length: 2.19, speed: 0.51}
    - {type: straight, length: 2.72, speed: 0.78}
    - {type: arc, radius: 1.25, angle_deg: -81, speed: 0.35}
    - {type: straight, length: 1.88, speed: 0.45}
    - {type: turn, angle_deg: -135}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
