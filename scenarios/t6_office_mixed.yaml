# T6: cluttered office: line, arc, line, turn in place, arc, line with speed changes 0.4-0.6 m/s, about 12 m
name: t6_office_mixed
description: "T6: cluttered office: line, arc, line, turn in place, arc, line with speed changes 0.4-0.6 m/s, about 12 m"
scene: ../scenes/cluttered_office.yaml
radar_config: ../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 16
rig:
  # The platform of every shipped run: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg and
  # pitched 2 deg up (rotation_xyzw of Rz(3 deg) Ry(-2 deg)); IMU 5 cm above the origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [3.2, 1.4]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.5
  turn_rate_deg: 22
  segments:
    - {type: straight, length: 3.6, speed: 0.6}
    - {type: arc, radius: 1.25, angle_deg: 90, speed: 0.45}
    - {type: straight, length: 1.5, speed: 0.4}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 1.5, speed: 0.6}
    - {type: arc, radius: 1.25, angle_deg: -90, speed: 0.45}
    - {type: straight, length: 1.5, speed: 0.5}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE). ATE and rotation: the larger of
# the earlier single-seed thresholds (17 cm, 1.0 deg) and 20% over the worst of seeds 101-808
# (12.1 cm, 0.97 deg on 2026-12-22; their means 8.3 cm, 0.64 deg; worst precision 0.926; session 14, with the
# floor update and the standstill's heading rate: 11.1 cm, 1.42 deg, means 7.0 cm, 0.65 deg):
# one seed's ATE moves by centimetres whenever the simulator redraws its noise, and a threshold inside
# that spread fails on changes that are no regression.
# The precision from measurement (0.928 on 2026-12-13) with a 30% margin.
# See scenarios/RESULTS.md.
thresholds: {max_ate_trans_rmse_m: 0.17, max_ate_rot_rmse_deg: 1.8, min_association_precision: 0.89}
