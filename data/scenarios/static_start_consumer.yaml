# 320 s drive with a consumer-grade MEMS IMU (MPU-6000 / ICM-20602 class) that
# starts with a 60 s static minute and a large gyro turn-on bias: 0.5 deg/s on
# the (down-pointing) z axis, so an uncorrected heading drifts by 30 deg over the
# static minute (the consumer preset's turn-on std is 0.3 deg/s, docs/imu-grades.md).
# 5 Hz RTK-like GNSS, one 30 s outage. For estimators that start without a heading
# and must estimate the gyro bias from the static start.
# Key reference: docs/simulator.md#scenario-yaml
name: static_start_consumer
seed: 31
start_time_s: 100000.0          # GPS s of week of the initial state
initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 45.0, speed_m_s: 0.0}
# Misalignment off, as in drive_mems.yaml; the exact turn-on bias replaces the drawn one.
imu: {rate_hz: 200, grade: consumer, gyro_misalignment_std_deg: 0, accel_misalignment_std_deg: 0,
      gyro_bias_deg_h: [600, -900, 1800]}
gnss:
  rate_hz: 5
  lever_arm_m: [0.20, 0.00, -0.80]   # antenna relative to the IMU, body FRD
  pos_std_m: [0.02, 0.02, 0.05]
  vel_std_m_s: [0.01, 0.01, 0.02]
  velocity: true
  outages_s: [[200, 230]]
segments:
  - {type: static, duration_s: 60}                 # 0-60: static start
  - {type: accelerate, duration_s: 10, speed_m_s: 12}
  - {type: cruise, duration_s: 20}                 # -> 90 s
  - repeat: 3                                      # 90-297: three 69 s blocks
    segments:
      - {type: turn, duration_s: 8, angle_deg: 90, bank_deg: 2}
      - {type: cruise, duration_s: 20}
      - {type: accelerate, duration_s: 8, speed_m_s: 18}
      - {type: cruise, duration_s: 15}
      - {type: accelerate, duration_s: 8, speed_m_s: 12}
      - {type: cruise, duration_s: 10}
  - {type: stop, duration_s: 8}
  - {type: static, duration_s: 15}                 # -> 320 s
