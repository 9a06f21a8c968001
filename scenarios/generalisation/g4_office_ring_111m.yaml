# G4 (generalisation set): once round an office floor's ring corridor and 12 m on, 111 m at 0.8 m/s
name: g4_office_ring_111m
description: "G4: office floor, the 2.2 m ring corridor once round and 12 m on, 111 m at 0.8 m/s, barometer"
scene: ../../scenes/generalisation/office_floor_ring.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 34
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 1.1]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.8
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 29.8}
    - {type: arc, radius: 1.1, angle_deg: 90}
    - {type: straight, length: 15.6}
    - {type: arc, radius: 1.1, angle_deg: 90}
    - {type: straight, length: 31.6}
    - {type: arc, radius: 1.1, angle_deg: 90}
    - {type: straight, length: 15.6}
    - {type: arc, radius: 1.1, angle_deg: 90}
    - {type: straight, length: 11.8}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
baro: {}
