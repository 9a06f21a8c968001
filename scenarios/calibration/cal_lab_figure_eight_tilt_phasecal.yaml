# The tilting figure-eight of cal_lab_figure_eight_tilt, with the same radar (device 1843) after its phase
# calibration: device1843_fine_doppler.cfg carries the compRangeBiasAndRxChanPhase line that
# `mrio phase-calibrate cal_lab_figure_eight_tilt.yaml` measured against a corner reflector at 1.5 m.
name: cal_lab_figure_eight_tilt_phasecal
description: "Calibration with tilting, phase-calibrated radar: a figure-eight of two 1.2 m circles in the lab at 0.4 m/s, about 15 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: device1843_fine_doppler.cfg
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
  vibration: {roll_pitch_deg: 6, z: 0.05, frequency: 0.3}
radar:
  device_seed: 1843
  time_offset: 0.015  # radar stamps run 15 ms late against the IMU clock: what mrio calibrate must find
