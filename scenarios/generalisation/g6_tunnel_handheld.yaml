# G6 (generalisation set): handheld down a service tunnel and back at 1.3 m/s, gait sway, a fast about-turn
name: g6_tunnel_handheld
description: "G6: service tunnel, handheld at 1.2 m, 1.3 m/s with gait sway, 90 deg/s about-turn, radar yawed 30 deg right, 68 m, barometer"
scene: ../../scenes/generalisation/service_tunnel.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 36
rig:
  # Held in the hand: radar 10 cm ahead and 5 cm above the body origin, looking 30 deg right of the walk.
  T_body_radar: {translation: [0.1, 0.0, 0.05], rotation_xyzw: [0, 0, -0.258819045, 0.965925826]}
  T_body_imu: {translation: [0.0, 0.0, 0.0], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 1.5]
  start_yaw_deg: 0
  height: 1.2
  speed: 1.3
  turn_rate_deg: 90
  segments:
    - {type: straight, length: 34.0}
    - {type: turn, angle_deg: 180}
    - {type: straight, length: 34.0}
    - {type: pause, duration: 2.0}
  vibration: {roll_pitch_deg: 2.0, z: 0.02, frequency: 1.8}
baro: {}
