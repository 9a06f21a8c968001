# The README's default: a small, fast run in the lab (about 9 s, 3.5 m): a line, a left arc, a line.
name: default_fast
description: "Small fast scenario: straight, 90 deg left arc, straight in the mocap lab"
scene: ../scenes/mocap_lab.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 7
rig:
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0, 0, 0, 1]}
  T_body_imu: {translation: [0.0, 0.0, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [1.5, 2.0]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.5
  segments:
    - {type: straight, length: 1.5}
    - {type: arc, radius: 1.0, angle_deg: 90}
    - {type: straight, length: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.002, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE), set from measurement
# (6.9 cm, 0.83 deg, precision 0.901 on 2026-12-13) with a 30% margin, and ATE at least 20% over the worst
# of seeds 101-808 (session 14, with the floor update and the standstill's heading rate: 9.4 cm, 0.67 deg;
# means 5.6 cm, 0.58 deg; before them 7.6 cm, mean 5.4 cm); see scenarios/RESULTS.md.
thresholds: {max_ate_trans_rmse_m: 0.12, max_ate_rot_rmse_deg: 1.5, min_association_precision: 0.87}
