# Training data for the learned motion model (held-out validation A): never scored; its own seed and motion.
name: val_1
description: "Motion-model training run: held-out validation A"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2102
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 98
  height: 0.5
  speed: 0.5
  turn_rate_deg: 22
  segments:
    - {type: straight, length: 0.53, speed: 0.38}
    - {type: pause, duration: 0.3}
    - {type: straight, length: 2.41, speed: 0.53}
    - {type: straight, length: 0.68, speed: 0.33}
    - {type: arc, radius: 1.18, angle_deg: 22, speed: 0.42}
    - {type: straight, length: 2.97, speed: 0.68}
    - {type: pause, duration: 1.04}
    - {type: pause, duration: 0.75}
    - {type: turn, angle_deg: 90}
    - {type: arc, radius: 1.91, angle_deg: -197, speed: 0.74}
    - {type: turn, angle_deg: 90}
    - {type: arc, radius: 0.75, angle_deg: -171, speed: 0.48}
    - {type: straight, length: 2.53, speed: 0.75}
    - {type: straight, length: 2.98, speed: 0.32}
    - {type: arc, radius: 0.52, angle_deg: -150, speed: 0.71}
    - {type: turn, angle_deg: 90}
    - {type: turn, angle_deg: -135}
    - {type: turn, angle_deg: 45}
    - {type: arc, radius: 1.29, angle_deg: -83, speed: 0.7}
    - {type: arc, radius: 1.67, angle_deg: -119, speed: 0.79}
    - {type: turn, angle_deg: 90}
    - {type: arc, radius: 0.75, angle_deg: 138, speed: 0.59}
    - {type: straight, length: 1.84, speed: 0.4}
    - {type: arc, radius: 1.15, angle_deg: -155, speed: 0.32}
    - {type: arc, radius: 2.87, angle_deg: -91, speed: 0.35}
    - {type: pause, duration: 1.48}
    - {type: pause, duration: 1.08}
    - {type: straight, length: 1.38, speed: 0.55}
    - {type: straight, length: 1.43, speed: 0.52}
    - {type: turn, angle_deg: 45}
    - {type: arc, radius: 1.13, angle_deg: 127, speed: 0.66}
    - {type: straight, length: 2.5, speed: 0.6}
    - {type: turn, angle_deg: 135}
    - {type: arc, radius: 2.83, angle_deg: 120, speed: 0.35}
    - {type: straight, length: 1.69, speed: 0.67}
    - {type: arc, radius: 1.74, angle_deg: -68, speed: 0.73}
    - {type: straight, length: 2.85, speed: 0.36}
    - {type: straight, length: 2.56, speed: 0.7}
    - {type: arc, radius: 0.6, angle_deg: 98, speed: 0.47}
    - {type: straight, length: 2.09, speed: 0.3}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
