# Calibration: a figure-eight of two 1.2 m circles in the lab at 0.4 m/s (0.33 rad/s), about 15 m
name: cal_lab_figure_eight
description: "Calibration: a figure-eight of two 1.2 m circles in the lab at 0.4 m/s (0.33 rad/s), about 15 m"
scene: ../scenes/mocap_lab.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 31
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 2.9]
  start_yaw_deg: 90
  height: 0.5
  speed: 0.4
  turn_rate_deg: 22
  segments:
    - {type: figure_eight, radius: 1.2}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE). ATE and rotation: the larger of
# the earlier single-seed thresholds (15 cm, 1.0 deg) and 20% over the worst of seeds 101-808
# (18.7 cm, 1.81 deg on 2026-12-22; their means 12.3 cm, 0.92 deg; worst precision 0.880; session 14, with the
# floor update and the standstill's heading rate: 11.6 cm, 2.32 deg, means 9.3 cm, 1.20 deg: its heading is
# what the floor costs, docs/filter.md):
# one seed's ATE moves by centimetres whenever the simulator redraws its noise, and a threshold inside
# that spread fails on changes that are no regression.
# The precision from measurement (0.876 on 2026-12-13) with a 30% margin.
# See scenarios/RESULTS.md.
thresholds: {max_ate_trans_rmse_m: 0.23, max_ate_rot_rmse_deg: 2.8, min_association_precision: 0.84}
