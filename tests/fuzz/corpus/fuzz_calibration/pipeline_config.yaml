pipeline:
  use_association: true
  use_matcher: true
  use_doppler: false
  use_gravity: true
  imu_velocity: true
  learned_velocity: true
  learned_velocity_sigma_mps: 0.03
  gravity_sigma_mps2: 0.3
  gravity_gate_chi2: 16.27
  map_all_points: true
  motion_model: lstm
  motion_model_file: /work/main/models/motion_lstm.mrio
state:
  accel_bias: false
  initial_accel_bias_sigma_mps2: 0.05
  accel_bias_random_walk: 0.001
  time_offset: false
  initial_time_offset_s: 0
  initial_time_offset_sigma_s: 0.01
  time_offset_random_walk: 1e-05
  extrinsic: false
  initial_extrinsic_rotation_sigma_rad: 0.05
  initial_extrinsic_translation_sigma_m: 0.03
  extrinsic_rotation_random_walk: 1e-05
  extrinsic_translation_random_walk: 1e-05
doppler:
  min_snr_db: 10
  inlier_threshold_mps: 0.2
  iterations: 60
  min_inliers: 6
  sigma_floor_mps: 0.08
  covariance_scale: 4
  vertical_scale: 8
  gate_chi2: 13.82
standstill:
  enabled: true
  max_doppler_mps: 0.05
  min_fraction: 0.9
  min_points: 8
  min_snr_db: 10
  max_horizontal_accel_mps2: 0.2
  max_yaw_rate_radps: 0.02
  velocity_sigma_mps: 0.03
  yaw_rate_sigma_radps: 0.002
  gate_chi2: 11.34
association:
  max_value_m2: 0.25
  forward_only: true
  forward_margin_m: 0.05
  max_lateral_m2: 0.09
  min_intensity_db: 10
  d_tau: 0.6
  use_predicted_motion: true
matcher:
  type: ndt
  ndt_resolution_m: 1
  ndt_step_size_m: 0.1
  ndt_min_points_per_cell: 3
  transformation_epsilon: 0.001
  max_iterations: 30
  icp_max_correspondence_m: 0.5
  min_points: 5
  keyframe_distance_m: 0.3
  keyframe_angle_deg: 10
  keyframe_interval_s: 0.5
  max_keyframes: 50
  map_voxel_m: 0.1
  min_point_sigma_m: 0.05
  covariance: distribution
  covariance_neighbours: 8
  covariance_radius_m: 1
  point_range_sigma_m: 0.05
  point_azimuth_sigma_deg: 2
  point_elevation_sigma_deg: 6
noise:
  gyro_noise_density: 5e-04
  gyro_bias_random_walk: 4e-05
  acceleration_density: 0.6
  imu_velocity_density: 0.15
  position_density: 0.005
  initial_position_sigma: 0.001
  initial_rotation_sigma: 0.01
  initial_yaw_sigma: 1e-04
  initial_velocity_sigma: 0.05
  initial_gyro_bias_sigma: 0.005
  measurement_position_floor: 0.01
  measurement_vertical_floor: 0.01
  measurement_rotation_floor: 0.005
ukf:
  alpha: 0.5
  beta: 2
  kappa: 0
  gate_chi2: 22.46
health:
  max_position_sigma_m: 10
  max_refused_in_a_row: 20
