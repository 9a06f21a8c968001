# Calibration with tilting: a figure-eight of two 1.2 m circles in the lab at 0.4 m/s (0.33 rad/s), about 15 m
name: cal_lab_figure_eight_tilt
description: "Calibration with tilting: a figure-eight of two 1.2 m circles in the lab at 0.4 m/s (0.33 rad/s), about 15 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: ../../hardware/configs/awr1843_calibration_fine_doppler.cfg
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
  # Tilting (+-6 deg roll and pitch at 0.3 Hz and its incommensurate multiples) and a 5 cm heave: a
  # calibration needs rotation about more than one axis, which the planar figure-eight alone lacks.
  vibration: {roll_pitch_deg: 6, z: 0.05, frequency: 0.3}
radar:
  device_seed: 1843  # one physical radar: the same phase mismatch in every run of it (see the _phasecal run)
  time_offset: 0.015  # radar stamps run 15 ms late against the IMU clock: what mrio calibrate must find
