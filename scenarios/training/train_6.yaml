# Training data for the learned motion model (mixed, slow): never scored; its own seed and motion.
name: train_6
description: "Motion-model training run: mixed, slow"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2085
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 53
  height: 0.5
  speed: 0.5
  turn_rate_deg: 22
  segments:
    - {type: turn, angle_deg: 90}
    - {type: turn, angle_deg: 135}
    - {type: pause, duration: 1.09}
    - {type: turn, angle_deg: -45}
    - {type: turn, angle_deg: -135}
    - {type: arc, radius: 0.61, angle_deg: -107, speed: 0.57}
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 1.68, speed: 0.32}
    - {type: arc, radius: 1.48, angle_deg: 158, speed: 0.58}
    - {type: straight, length: 2.19, speed: 0.69}
    - {type: straight, length: 1.55, speed: 0.77}
    - {type: turn, angle_deg: 90}
    - {type: arc, radius: 2.99, angle_deg: -115, speed: 0.58}
    - {type: arc, radius: 2.5, angle_deg: -177, speed: 0.41}
    - {type: pause, duration: 1.3}
    - {type: arc, radius: 1.82, angle_deg: 27, speed: 0.33}
    - {type: straight, length: 0.66, speed: 0.32}
    - {type: arc, radius: 0.98, angle_deg: 61, speed: 0.51}
    - {type: straight, length: 1.44, speed: 0.41}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 1.12, speed: 0.49}
    - {type: pause, duration: 0.57}
    - {type: arc, radius: 2.0, angle_deg: 70, speed: 0.36}
    - {type: arc, radius: 0.62, angle_deg: 84, speed: 0.45}
    - {type: straight, length: 0.58, speed: 0.68}
    - {type: straight, length: 2.14, speed: 0.65}
    - {type: arc, radius: 1.44, angle_deg: -140, speed: 0.79}
    - {type: turn, angle_deg: -45}
    - {type: pause, duration: 1.38}
    - {type: arc, radius: 2.97, angle_deg: -39, speed: 0.76}
    - {type: arc, radius: 2.54, angle_deg: -67, speed: 0.65}
    - {type: arc, radius: 2.82, angle_deg: -30, speed: 0.43}
    - {type: arc, radius: 2.11, angle_deg: -41, speed: 0.4}
    - {type: straight, length: 1.49, speed: 0.51}
    - {type: straight, length: 1.52, speed: 0.37}
    - {type: turn, angle_deg: -90}
    - {type: arc, radius: 2.12, angle_deg: -159, speed: 0.46}
    - {type: straight, length: 1.45, speed: 0.62}
    - {type: arc, radius: 1.39, angle_deg: 193, speed: 0.66}
    - {type: turn, angle_deg: -45}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
