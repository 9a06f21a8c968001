# G7 (generalisation set, issue 15): up a 6% garage ramp and back down. The floor under the radar climbs
# 0.72 m over 12 m: the floor update, the map's height and the registration's vertical meet a slope that no
# tuning run has. No barometer.
name: g7_garage_ramp
description: "G7: garage ramp, up a 12 m ramp at 6% to the upper level, an about-turn, back down, 0.8 m/s, 53 m, no barometer"
scene: ../../scenes/generalisation/garage_ramp.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 37
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [2.0, 1.2]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.8
  turn_rate_deg: 30
  segments:
    - {type: straight, length: 6.0}
    - {type: straight, length: 12.0, grade: 0.06}
    - {type: straight, length: 6.0}
    - {type: arc, radius: 1.5, angle_deg: 180}
    - {type: straight, length: 6.0}
    - {type: straight, length: 12.0, grade: -0.06}
    - {type: straight, length: 6.0}
    - {type: pause, duration: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
