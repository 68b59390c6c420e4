# The drive_mems trajectory (600 s, automotive-grade MEMS, 1 Hz RTK-like GNSS,
# two 60 s outages during manoeuvres) with the IMU mounted at 90 deg yaw to the
# vehicle: the IMU's x axis points to the vehicle's right, so the truth heading
# is the track heading + 90 deg. The antenna is where it is in drive_mems.yaml,
# its lever arm rotated into the IMU axes. drive_mounted_135.yaml: the same at 135 deg.
# Key reference: docs/simulator.md#scenario-yaml
name: drive_mounted_90
seed: 42
start_time_s: 100000.0          # GPS s of week of the initial state
initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 0.0, speed_m_s: 0.0}
# Misalignment off, as in drive_mems.yaml (the estimators do not model it).
imu: {rate_hz: 200, grade: automotive, gyro_misalignment_std_deg: 0, accel_misalignment_std_deg: 0}
mounting: {rpy_deg: [0, 0, 90]}  # IMU frame = vehicle frame rotated 90 deg about its down axis
gnss:
  rate_hz: 1
  lever_arm_m: [0.30, -1.72, -1.49]  # drive_mems's [1.72, 0.30, -1.49] (vehicle axes) in IMU axes
  pos_std_m: [0.02, 0.02, 0.05]
  vel_std_m_s: [0.01, 0.01, 0.02]
  velocity: true
  outages_s: [[200, 260], [400, 460]]
segments:
  - {type: static, duration_s: 60}                 # 0-60: static (alignment)
  - {type: accelerate, duration_s: 10, speed_m_s: 15}
  - {type: cruise, duration_s: 30}                 # -> 100 s
  - repeat: 4                                      # 100-500: four 100 s blocks
    segments:
      - {type: turn, duration_s: 8, angle_deg: 90, bank_deg: 2}
      - {type: cruise, duration_s: 20}
      - {type: climb, duration_s: 6, pitch_deg: 2}
      - {type: cruise, duration_s: 20}
      - {type: climb, duration_s: 6, pitch_deg: 0}
      - {type: accelerate, duration_s: 10, speed_m_s: 20}
      - {type: cruise, duration_s: 12}
      - {type: accelerate, duration_s: 10, speed_m_s: 15}
      - {type: cruise, duration_s: 8}
  - {type: turn, duration_s: 10, angle_deg: -180, bank_deg: -3}
  - {type: cruise, duration_s: 52}
  - {type: stop, duration_s: 8}
  - {type: static, duration_s: 30}                 # -> 600 s
