# T1: one and a quarter circles of radius 1.3 m in the lab at 0.45 m/s (0.35 rad/s), about 10 m
name: t1_lab_circle
description: "T1: one and a quarter circles of radius 1.3 m in the lab at 0.45 m/s (0.35 rad/s), about 10 m"
scene: ../scenes/mocap_lab.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 11
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 1.6]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.45
  turn_rate_deg: 22
  segments:
    - {type: arc, radius: 1.3, angle_deg: 440}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE). ATE and rotation: the larger of
# the earlier single-seed thresholds (10 cm, 1.5 deg) and 20% over the worst of seeds 101-808
# (11.9 cm, 2.01 deg on 2026-12-22; their means 8.7 cm, 0.93 deg; worst precision 0.886):
# one seed's ATE moves by centimetres whenever the simulator redraws its noise, and a threshold inside
# that spread fails on changes that are no regression.
# The precision from measurement (0.890 on 2026-12-13) with a 30% margin.
# See scenarios/RESULTS.md.
thresholds: {max_ate_trans_rmse_m: 0.15, max_ate_rot_rmse_deg: 2.5, min_association_precision: 0.85}
