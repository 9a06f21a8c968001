T_body_radar: {translation: [0.15, 0, 0.2], rotation_xyzw: [0, 0, 0.7071068, 0.7071068]}
radar_time_offset_s: 0.0184
