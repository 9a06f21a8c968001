# LT3 (long tuning run): four figure-eights of two 1.2 m circles in the lab at 0.6 m/s (0.5 rad/s), about 60 m
name: lt3_lab_figure_eights
description: "LT3 (long tuning): four figure-eights of two 1.2 m circles in the lab at 0.6 m/s, about 60 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 43
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 2.9]
  start_yaw_deg: 90
  height: 0.5
  speed: 0.6
  turn_rate_deg: 30
  segments:
    - {type: figure_eight, radius: 1.2}
    - {type: figure_eight, radius: 1.2}
    - {type: figure_eight, radius: 1.2}
    - {type: figure_eight, radius: 1.2}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
