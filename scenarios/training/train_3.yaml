# Training data for the learned motion model (s-curves and speed changes): never scored; its own seed and motion.
name: train_3
description: "Motion-model training run: s-curves and speed changes"
scene: ../../scenes/cluttered_office.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 2034
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [0.0, 0.0]
  start_yaw_deg: 124
  height: 0.5
  speed: 0.5
  turn_rate_deg: 30
  segments:
    - {type: turn, angle_deg: -90}
    - {type: straight, length: 0.82, speed: 0.4}
    - {type: arc, radius: 2.99, angle_deg: -81, speed: 0.3}
    - {type: straight, length: 1.55, speed: 0.68}
    - {type: arc, radius: 2.39, angle_deg: -99, speed: 0.62}
    - {type: turn, angle_deg: 135}
    - {type: straight, length: 2.62, speed: 0.75}
    - {type: turn, angle_deg: 135}
    - {type: turn, angle_deg: -135}
    - {type: straight, length: 2.11, speed: 0.65}
    - {type: turn, angle_deg: 90}
    - {type: pause, duration: 0.38}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 0.74, speed: 0.27}
    - {type: arc, radius: 0.62, angle_deg: 26, speed: 0.29}
    - {type: straight, length: 2.38, speed: 0.35}
    - {type: arc, radius: 0.73, angle_deg: -22, speed: 0.77}
    - {type: straight, length: 1.75, speed: 0.28}
    - {type: straight, length: 2.46, speed: 0.47}
    - {type: straight, length: 1.84, speed: 0.36}
    - {type: arc, radius: 0.87, angle_deg: -90, speed: 0.58}
    - {type: arc, radius: 1.54, angle_deg: 105, speed: 0.65}
    - {type: arc, radius: 2.55, angle_deg: -108, speed: 0.65}
    - {type: turn, angle_deg: 45}
    - {type: straight, length: 2.11, speed: 0.6}
    - {type: arc, radius: 2.51, angle_deg: -28, speed: 0.61}
    - {type: straight, length: 1.58, speed: 0.46}
    - {type: straight, length: 1.15, speed: 0.63}
    - {type: arc, radius: 1.64, angle_deg: -191, speed: 0.6}
    - {type: straight, length: 0.85, speed: 0.39}
    - {type: straight, length: 1.15, speed: 0.63}
    - {type: arc, radius: 2.63, angle_deg: 117, speed: 0.78}
    - {type: arc, radius: 0.57, angle_deg: 102, speed: 0.5}
    - {type: straight, length: 2.72, speed: 0.29}
    - {type: arc, radius: 0.92, angle_deg: -65, speed: 0.38}
    - {type: straight, length: 2.47, speed: 0.4}
    - {type: straight, length: 2.25, speed: 0.77}
    - {type: straight, length: 2.97, speed: 0.74}
    - {type: straight, length: 0.82, speed: 0.27}
    - {type: arc, radius: 2.61, angle_deg: 126, speed: 0.43}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
