# T2: lines joined by 90 deg turns in place (0.38 rad/s) in the lab at 0.5 m/s, about 9.6 m
name: t2_lab_sharp_turns
description: "T2: lines joined by 90 deg turns in place (0.38 rad/s) in the lab at 0.5 m/s, about 9.6 m"
scene: ../scenes/mocap_lab.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 12
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 2.0]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.5
  turn_rate_deg: 22
  segments:
    - {type: straight, length: 4.0}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 1.6}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 4.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE), set from measurement
# (12.9 cm, 1.30 deg, precision 0.904 on 2026-12-13) with a 30% margin; see scenarios/RESULTS.md. Rotation at
# least 20% over the worst of seeds 101-808 (session 14, with the floor update and the standstill's heading
# rate: 13.2 cm, 1.72 deg; means 8.7 cm, 0.81 deg).
thresholds: {max_ate_trans_rmse_m: 0.20, max_ate_rot_rmse_deg: 2.1, min_association_precision: 0.87}
