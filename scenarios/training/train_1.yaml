# Training data for the learned motion model (lines and sharp turns): never scored; its own seed and motion.
name: train_1
description: "Motion-model training run: lines and sharp turns"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2000
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 310
  height: 0.5
  speed: 0.5
  turn_rate_deg: 18
  segments:
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 0.91, speed: 0.28}
    - {type: arc, radius: 1.05, angle_deg: -113, speed: 0.49}
    - {type: turn, angle_deg: 135}
    - {type: turn, angle_deg: 45}
    - {type: straight, length: 2.37, speed: 0.62}
    - {type: straight, length: 2.28, speed: 0.79}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 2.86, speed: 0.7}
    - {type: arc, radius: 2.25, angle_deg: -84, speed: 0.35}
    - {type: straight, length: 1.29, speed: 0.3}
    - {type: straight, length: 1.23, speed: 0.72}
    - {type: turn, angle_deg: -90}
    - {type: turn, angle_deg: 135}
    - {type: straight, length: 1.71, speed: 0.45}
    - {type: arc, radius: 1.44, angle_deg: 144, speed: 0.32}
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 2.28, speed: 0.5}
    - {type: straight, length: 0.56, speed: 0.7}
    - {type: turn, angle_deg: -90}
    - {type: turn, angle_deg: -45}
    - {type: turn, angle_deg: 135}
    - {type: straight, length: 2.68, speed: 0.36}
    - {type: turn, angle_deg: -90}
    - {type: straight, length: 2.82, speed: 0.41}
    - {type: turn, angle_deg: 90}
    - {type: turn, angle_deg: 45}
    - {type: arc, radius: 1.49, angle_deg: -96, speed: 0.51}
    - {type: arc, radius: 2.65, angle_deg: -46, speed: 0.28}
    - {type: straight, length: 0.75, speed: 0.74}
    - {type: straight, length: 1.02, speed: 0.4}
    - {type: straight, length: 2.08, speed: 0.65}
    - {type: straight, length: 2.81, speed: 0.67}
    - {type: turn, angle_deg: 45}
    - {type: straight, length: 1.18, speed: 0.37}
    - {type: straight, length: 2.38, speed: 0.26}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 2.46, speed: 0.51}
    - {type: turn, angle_deg: -135}
    - {type: turn, angle_deg: 45}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
