# R1: the real handheld bag's set-up, simulated, to compare clouds with `mrio stats` (docs/simulator.md):
# an IWR6843AOP with a .cfg that quantises as the bag's does, mounted as the bag's calibration says (upside
# down, looking 45.7 deg right and 9 deg down), carried by hand at 1.2 m: 10 s standing still, then two laps
# of a 3.5 x 2.5 m loop at 0.9 m/s with gait sway, in a hall of the size the bag's ranges show. Not part of
# any accuracy set: it is how the simulator is checked against the chip.
name: r1_bag_handheld
description: "R1: IWR6843AOP carried by hand, 10 s still then two 3.5 x 2.5 m laps, in a 14 x 9 m hall (the real bag's set-up)"
scene: ../../scenes/handheld_hall.yaml
radar_config: ../../hardware/configs/iwr6843aop_handheld_10fps.cfg
seed: 61
rig:
  # The bag's calibration (ti_mmwave_rospkg_demo.calib.yaml, read as mrio import-rosbag reads it).
  T_body_radar: {translation: [0.03, 0.03, -0.06], rotation_xyzw: [-0.91868123, 0.38694684, 0.07175711, 0.03388005]}
  T_body_imu: {translation: [0.0, 0.0, 0.0], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [5.75, 3.25]
  start_yaw_deg: 0
  height: 1.2
  speed: 0.9
  turn_rate_deg: 40
  segments:
    - {type: pause, duration: 10.0}
    - {type: straight, length: 2.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 1.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 2.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 1.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 2.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 1.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 2.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: straight, length: 1.5}
    - {type: arc, radius: 0.5, angle_deg: 90}
    - {type: pause, duration: 3.0}
  # The hand sways while walking, from the first step; the first 11 s it lies still (the bag's gyro shows its
  # noise floor alone there).
  vibration: {roll_pitch_deg: 2.0, z: 0.02, frequency: 1.8, start: 10.5, fade: 1.0}
radar:
  array: iwr6843aop
  # The AOP's patches see wide in both planes; the rays cover what aoaFovCfg lets through.
  fov_az_deg: 140
  fov_el_deg: 140
  beamwidth_az_deg: 110
  beamwidth_el_deg: 110
  ray_step_az_deg: 1.0
  ray_step_el_deg: 2.0
  # Chosen on the bag's SNR above the detection floor and its persistence standing still (docs/simulator.md).
  snr_reference_db: 12
  max_points: 100
  speckle: geometric
  false_alarm_model: cfar
# The 3-leg multipath on; the near field off: of the bag's 423 Doppler outliers while moving, 3 lie under 1 m
# (its points there are static objects, Doppler-consistent), so the chip shows no return fixed to the radar
# while it moves (calibDcRangeSig takes out the TX-RX leakage).
phenomena: {near_field: false, asymmetric_multipath: true}
