# comma_highway: 60 s of a car on the I-280 (comma2k19 Example_1, MIT licence), phone-class IMU at ~104 Hz
# (raw gyro), u-blox fixes at 10 Hz with no std and a time lag, a start in motion at 8 m/s. See README.md.
# Nothing about the attitude, the mounting or the time lag is given: the heading comes from the data.
imu:
  file: imu.csv
  format: rates
  rate_hz: 104.4
  noise:
    # Phone-class MEMS, uncalibrated gyro (its raw bias is ~0.07 rad/s on one axis at the start).
    arw_deg_sqrt_h: 1.0
    vrw_m_s_sqrt_h: 0.5
    gyro_bias_std_deg_h: 20000
    accel_bias_std_mgal: 50000
    gyro_scale_std_ppm: 10000
    accel_scale_std_ppm: 10000
    corr_time_h: 1
gnss:
  file: gnss.txt
  format: i2nav
  lever_arm_m: [0.0, 0.0, 0.0]   # antenna in the same windscreen unit; not documented
  use_velocity: false
initial:
  align: motion
  pos_std_m: [1.0, 1.0, 2.0]
  vel_std_m_s: [0.3, 0.3, 0.3]
  rpy_std_deg: [2.0, 2.0, 10.0]
output_dir: ../../out/comma_highway
