# G2 (generalisation set): a 70 m loop of the garage's lanes with the radar mounted upside down, turns in place
name: g2_garage_upside_down
description: "G2: pillar garage, 70 m loop at 0.9 m/s, radar upside down, turns in place (one full turn), barometer"
scene: ../../scenes/generalisation/pillar_garage.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 32
rig:
  # Radar upside down (rolled 180 deg about its boresight), 15 cm ahead and 20 cm above the body origin.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [1, 0, 0, 0]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 6.5]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.9
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 22.5}
    - {type: arc, radius: 3.0, angle_deg: 90}
    - {type: straight, length: 5.0}
    - {type: arc, radius: 3.0, angle_deg: 90}
    - {type: straight, length: 22.5}
    - {type: turn, angle_deg: 90}
    - {type: straight, length: 11.0}
    - {type: turn, angle_deg: 90}
    - {type: pause, duration: 1.0}
    - {type: turn, angle_deg: 360, rate_deg: 45}
    - {type: pause, duration: 2.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
baro: {}
