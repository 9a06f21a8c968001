# L2 (long): 12.5 m down the corridor, turn in place, 12.5 m back at 0.55 m/s, about 25 m
name: l2_corridor_long
description: "L2 (long): 12.5 m down the corridor, turn in place, 12.5 m back at 0.55 m/s, about 25 m"
scene: ../scenes/office_corridor.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 22
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [1.0, 1.2]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.55
  turn_rate_deg: 22
  segments:
    - {type: straight, length: 12.5}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 12.5}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE), set from measurement
# (15.8 cm, 1.10 deg, precision 0.980 on 2026-12-13) with a 30% margin; see scenarios/RESULTS.md.
thresholds: {max_ate_trans_rmse_m: 0.25, max_ate_rot_rmse_deg: 1.5, min_association_precision: 0.94}
