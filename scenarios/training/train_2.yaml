# Training data for the learned motion model (circles and arcs): never scored; its own seed and motion.
name: train_2
description: "Motion-model training run: circles and arcs"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2017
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
    - {type: arc, radius: 2.4, angle_deg: -162, speed: 0.28}
    - {type: arc, radius: 1.52, angle_deg: 164, speed: 0.68}
    - {type: arc, radius: 1.93, angle_deg: -27, speed: 0.47}
    - {type: arc, radius: 2.81, angle_deg: -148, speed: 0.64}
    - {type: arc, radius: 0.87, angle_deg: -182, speed: 0.59}
    - {type: arc, radius: 0.75, angle_deg: 131, speed: 0.63}
    - {type: arc, radius: 1.89, angle_deg: 42, speed: 0.29}
    - {type: arc, radius: 0.59, angle_deg: -175, speed: 0.34}
    - {type: arc, radius: 2.57, angle_deg: 71, speed: 0.49}
    - {type: arc, radius: 0.84, angle_deg: 75, speed: 0.68}
    - {type: arc, radius: 1.58, angle_deg: -196, speed: 0.28}
    - {type: arc, radius: 0.6, angle_deg: -79, speed: 0.72}
    - {type: arc, radius: 0.55, angle_deg: 34, speed: 0.45}
    - {type: arc, radius: 2.3, angle_deg: 86, speed: 0.33}
    - {type: arc, radius: 2.75, angle_deg: -49, speed: 0.3}
    - {type: arc, radius: 1.8, angle_deg: 47, speed: 0.71}
    - {type: arc, radius: 1.28, angle_deg: -139, speed: 0.43}
    - {type: arc, radius: 1.33, angle_deg: 97, speed: 0.75}
    - {type: arc, radius: 2.27, angle_deg: -99, speed: 0.55}
    - {type: arc, radius: 2.42, angle_deg: 162, speed: 0.35}
    - {type: arc, radius: 0.66, angle_deg: -44, speed: 0.73}
    - {type: arc, radius: 2.31, angle_deg: -71, speed: 0.3}
    - {type: arc, radius: 2.83, angle_deg: -137, speed: 0.47}
    - {type: arc, radius: 2.45, angle_deg: -189, speed: 0.74}
    - {type: arc, radius: 1.63, angle_deg: -185, speed: 0.29}
    - {type: arc, radius: 1.99, angle_deg: 91, speed: 0.33}
    - {type: arc, radius: 2.81, angle_deg: -143, speed: 0.42}
    - {type: arc, radius: 1.53, angle_deg: 27, speed: 0.41}
    - {type: arc, radius: 0.81, angle_deg: 196, speed: 0.49}
    - {type: arc, radius: 2.7, angle_deg: 160, speed: 0.74}
    - {type: arc, radius: 0.92, angle_deg: -69, speed: 0.52}
    - {type: arc, radius: 2.75, angle_deg: 20, speed: 0.4}
    - {type: arc, radius: 2.2, angle_deg: 97, speed: 0.59}
    - {type: arc, radius: 0.7, angle_deg: -99, speed: 0.39}
    - {type: arc, radius: 1.62, angle_deg: 93, speed: 0.64}
    - {type: arc, radius: 1.83, angle_deg: 110, speed: 0.37}
    - {type: arc, radius: 2.05, angle_deg: -128, speed: 0.59}
    - {type: arc, radius: 1.64, angle_deg: -123, speed: 0.45}
    - {type: arc, radius: 1.95, angle_deg: -21, speed: 0.73}
    - {type: arc, radius: 1.68, angle_deg: -31, speed: 0.74}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
