# W1: T6 with four people walking through the office (issue 16 item 3): the same motion, seed and radar
name: w1_office_walkers
description: "W1: cluttered office with four walkers, T6 motion (line, arc, line, turn in place, arc, line), about 12 m"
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
# Four people walking between random free places of the office at 1.2 m/s (+-20%), pausing up to 2 s. They
# occlude the scene, return with their own Doppler (walk plus limb swing) and are labelled `actor`.
walkers: {count: 4, seed: 3}
# Regression thresholds for the main variant (milli-rio, origin-aligned ATE), set from measurement
# (13.7 cm, 1.37 deg, precision 0.857 on 2026-12-17; t6 on the same seed 6.6 cm, 0.75 deg, 0.927) with a 30%
# margin; see scenarios/RESULTS.md. Over seeds 101-404 the walkers cost no ATE (t6 10.6 cm mean, w1 6.9 cm).
thresholds: {max_ate_trans_rmse_m: 0.18, max_ate_rot_rmse_deg: 1.8, min_association_precision: 0.82}
