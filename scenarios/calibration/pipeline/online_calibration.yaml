# `mrio run --config` settings for an online calibration run (docs/calibration.md): the radar-IMU time offset,
# the radar extrinsic and the accelerometer bias estimated by the filter. Use it on a recording of the
# calibration dance (cal_lab_dance.yaml: rocking about every axis, accelerations of 1 m/s^2 and more);
# `mrio run --calibration` gives the starting values. Read the result from metrics.json's final_state.
state:
  time_offset: true
  extrinsic: true
  accel_bias: true
noise:
  # Velocity from the accelerometer at close to its own noise (the part's density is 0.004 m/s^2/sqrt(Hz);
  # the default 0.15 also covers tilt errors on long odometry runs). The acceleration is what shows the
  # extrinsic's yaw and the delay to the Doppler: at 0.15 the dance ends 0.6-1.3 deg off, at 0.02 within
  # 0.4 deg (chosen on seeds 31-34 of device 1843, checked on devices 1844 and 1845, seeds 35-38).
  imu_velocity_density: 0.02
