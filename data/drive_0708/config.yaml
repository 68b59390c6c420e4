# drive_0708: consumer MEMS IMU (100 Hz, rates in sensor axes) + RTK GNSS (4 Hz), see README.md.
imu:
  file: imu.csv
  format: rates
  rate_hz: 100
  # R_b_s = R(180, -6.79, 185.35)^T of the data authors (README), as ZYX angles of R_b_s:
  # maps the static mean accel [0.1177, 0.0308, 1.0056] g to [-0.0003, 0.0197, -1.0127] g.
  mounting_rpy_deg: [-179.36394952, 6.76028246, -174.61243248]
  time_offset_s: -0.125
  noise:
    # The authors' tuning (0.0038 deg/s/sqrt(Hz) = 0.23 deg/sqrt(h), 70 ug/sqrt(Hz) = 0.04 m/s/sqrt(h))
    # is for their low-pass filtered log. Unfiltered, engine vibration dominates: the std of
    # 1 s means over the static start gives these per-axis random walks (sensor axes ~ body axes).
    arw_deg_sqrt_h: [3.0, 2.5, 0.5]
    vrw_m_s_sqrt_h: [0.25, 1.1, 0.75]
    gyro_bias_std_deg_h: 500
    accel_bias_std_mgal: 20000
    gyro_scale_std_ppm: 5000
    accel_scale_std_ppm: 5000
    corr_time_h: 0.25
gnss:
  file: gnss_1934_sf.pos
  format: rtklib
  lever_arm_m: [0.0, -0.05, 0.0]
  # The receiver's velocities are not used: their innovations against the IMU are 1.7-1.9 times their
  # stated std (0.059 m/s) with 0.2-0.4 m/s jumps in the tight turns, and using them makes the outage
  # bridging worse (ekf 30 s outages: 15.5 m with, 14.7 m without; see out/ekf_innovations.csv).
  use_velocity: false
initial:
  align: motion                  # roll/pitch by levelling on the static start, heading by the Gaussian-sum yaw estimator
  pos_std_m: [0.05, 0.05, 0.1]
  vel_std_m_s: [0.05, 0.05, 0.05]
  rpy_std_deg: [2.0, 2.0, 10.0]
ekf:
  # A car: no lateral or vertical velocity at the IMU (std covers the unknown IMU-to-rear-axle offset
  # in the tight parking-lot turns).
  nhc: true
  nhc_std_m_s: 0.2
output_dir: ../../out/drive_0708
