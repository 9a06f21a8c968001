# LT8 (long tuning run): a lap round the columns of a bare loading bay at 0.8 m/s, a turn in place, the lap
# the other way. The tuning set's only scene whose floor returns as a layer (sparse, like the generalisation
# set's hall and garage but its own layout): the floor update's settings are chosen on it too.
name: lt8_loading_bay_loops
description: "LT8 (long tuning): laps round the columns of a bare 26 x 12 m loading bay at 0.8 m/s, both ways, about 101 m"
scene: ../../scenes/loading_bay.yaml
radar_config: ../../hardware/configs/awr1843_milli_rio_20fps.cfg
seed: 48
rig:
  # The shipped platform: radar 15 cm ahead and 20 cm above the body origin, yawed 3 deg, pitched 2 deg up.
  T_body_radar: {translation: [0.15, 0.0, 0.2], rotation_xyzw: [0.000456851, -0.017446426, 0.026172961, 0.999505072]}
  T_body_imu: {translation: [0.0, 0.02, 0.05], rotation_xyzw: [0, 0, 0, 1]}
trajectory:
  start: [4.0, 2.5]
  start_yaw_deg: 0
  height: 0.5
  speed: 0.8
  turn_rate_deg: 30
  segments:
    # anticlockwise round the bay, outside the columns
    - {type: straight, length: 16.0}
    - {type: arc, radius: 2.0, angle_deg: 90}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 2.0, angle_deg: 90}
    - {type: straight, length: 16.0}
    - {type: arc, radius: 2.0, angle_deg: 90}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 2.0, angle_deg: 90}
    - {type: pause, duration: 1.5}
    - {type: turn, angle_deg: 180}
    - {type: pause, duration: 1.0}
    # and clockwise
    - {type: arc, radius: 2.0, angle_deg: -90}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 2.0, angle_deg: -90}
    - {type: straight, length: 16.0}
    - {type: arc, radius: 2.0, angle_deg: -90}
    - {type: straight, length: 3.0}
    - {type: arc, radius: 2.0, angle_deg: -90}
    - {type: straight, length: 16.0}
    - {type: pause, duration: 1.0}
  vibration: {roll_pitch_deg: 0.2, z: 0.0015, frequency: 2.5}
