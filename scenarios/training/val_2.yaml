# Training data for the learned motion model (held-out validation B): never scored; its own seed and motion.
name: val_2
description: "Motion-model training run: held-out validation B"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2119
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 154
  height: 0.5
  speed: 0.5
  turn_rate_deg: 18
  segments:
    - {type: arc, radius: 1.98, angle_deg: 65, speed: 0.69}
    - {type: straight, length: 2.08, speed: 0.79}
    - {type: arc, radius: 1.21, angle_deg: -28, speed: 0.5}
    - {type: turn, angle_deg: 135}
    - {type: pause, duration: 1.4}
    - {type: arc, radius: 2.86, angle_deg: 95, speed: 0.74}
    - {type: straight, length: 1.33, speed: 0.6}
    - {type: straight, length: 0.53, speed: 0.38}
    - {type: arc, radius: 1.64, angle_deg: 128, speed: 0.49}
    - {type: straight, length: 1.18, speed: 0.27}
    - {type: arc, radius: 0.96, angle_deg: -24, speed: 0.73}
    - {type: turn, angle_deg: 90}
    - {type: arc, radius: 2.87, angle_deg: -49, speed: 0.35}
    - {type: straight, length: 1.44, speed: 0.45}
    - {type: straight, length: 2.97, speed: 0.33}
    - {type: arc, radius: 2.91, angle_deg: 44, speed: 0.76}
    - {type: arc, radius: 1.16, angle_deg: -65, speed: 0.69}
    - {type: straight, length: 2.9, speed: 0.6}
    - {type: arc, radius: 1.67, angle_deg: 100, speed: 0.54}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 1.98, speed: 0.77}
    - {type: straight, length: 2.63, speed: 0.78}
    - {type: turn, angle_deg: -45}
    - {type: pause, duration: 0.86}
    - {type: straight, length: 2.45, speed: 0.41}
    - {type: pause, duration: 0.42}
    - {type: arc, radius: 1.69, angle_deg: 33, speed: 0.74}
    - {type: turn, angle_deg: 45}
    - {type: arc, radius: 2.23, angle_deg: -124, speed: 0.35}
    - {type: straight, length: 2.73, speed: 0.52}
    - {type: arc, radius: 2.02, angle_deg: 151, speed: 0.26}
    - {type: straight, length: 1.45, speed: 0.52}
    - {type: pause, duration: 0.59}
    - {type: straight, length: 2.96, speed: 0.34}
    - {type: turn, angle_deg: -90}
    - {type: arc, radius: 1.33, angle_deg: 137, speed: 0.56}
    - {type: straight, length: 0.65, speed: 0.36}
    - {type: pause, duration: 0.45}
    - {type: straight, length: 2.58, speed: 0.68}
    - {type: arc, radius: 1.29, angle_deg: -37, speed: 0.75}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
