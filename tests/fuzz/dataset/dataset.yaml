format_version: 1
source: simulation
rig:
  T_body_radar:
    - [1, 0, 0, 0.15]
    - [0, 1, 0, 0]
    - [0, 0, 1, 0.2]
    - [0, 0, 0, 1]
  T_body_imu:
    - [1, 0, 0, 0]
    - [0, 1, 0, 0]
    - [0, 0, 1, 0.05]
    - [0, 0, 0, 1]
radar:
  model: AWR1843
  config: awr1843_milli_rio_20fps.cfg
  frame_rate_hz: 20
  range_resolution_m: 0.04391491083984375
  max_range_m: 20
  radial_velocity_resolution_mps: 0.2853470489918372
  max_radial_velocity_mps: 2.2827763919346977
  azimuth_fov_deg: 120
  elevation_fov_deg: 40
imu:
  update_rate: 200
  gyroscope_noise_density: 5e-04
  gyroscope_random_walk: 4e-05
  accelerometer_noise_density: 0.004
  accelerometer_random_walk: 0.006
provenance:
  scenario: "default_fast"
  scenario_file: "scenarios/default_fast.yaml"
  scene: "mocap_lab"
  seed: "7"
  tool: "mrio simulate 0.1.0"
