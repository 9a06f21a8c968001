#Accelerometers
accelerometer_noise_density: 1.86e-03
accelerometer_random_walk:   4.33e-04
#Gyroscopes
gyroscope_noise_density:     1.87e-04
gyroscope_random_walk:       2.66e-05
rostopic:                    /imu0
update_rate:                 400.0
