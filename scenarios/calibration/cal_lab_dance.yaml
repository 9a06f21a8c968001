# The calibration dance: what the online time offset and extrinsic (state.time_offset, state.extrinsic) need
# to converge. Three figure-eights at 0.7 m/s with starts, stops and turns in place, while the radar rocks
# +-10 deg in roll and pitch and bobs 3 cm at 1 Hz (a hand waving the rig about every axis). The radar is the
# tilting figure-eight's device 1843, phase-calibrated against a corner reflector at 3 m placed to 3 mm
# (device1843_fine_doppler_3m.cfg, from `mrio phase-calibrate cal_lab_figure_eight_tilt.yaml --distance 3
# --placement-sigma 0.003`): a reflector 1 cm off at 1.5 m steers the array by 0.3 deg, which no fit can tell
# from the mount. Run with the pipeline settings of pipeline/online_calibration.yaml (docs/calibration.md).
name: cal_lab_dance
description: "Calibration dance: three figure-eights of 1.2 m circles at 0.7 m/s with stops and turns in place, rocking 10 deg at 1 Hz, about 47 m"
scene: ../../scenes/mocap_lab.yaml
radar_config: device1843_fine_doppler_3m.cfg
seed: 31
rig:
  # The platform of every shipped run (as cal_lab_figure_eight_tilt).
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 2.9]
  start_yaw_deg: 90
  height: 0.5
  speed: 0.7
  max_accel: 1.0
  turn_rate_deg: 45
  max_yaw_accel_deg: 90
  segments:
    - {type: figure_eight, radius: 1.2}
    - {type: pause, duration: 0.5}
    - {type: turn, angle_deg: 180}
    - {type: figure_eight, radius: 1.2}
    - {type: pause, duration: 0.5}
    - {type: turn, angle_deg: -180}
    - {type: figure_eight, radius: 1.2}
  vibration: {roll_pitch_deg: 10, z: 0.03, frequency: 1.0}
radar:
  device_seed: 1843
  time_offset: 0.015  # radar stamps run 15 ms late against the IMU clock
