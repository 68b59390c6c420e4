# The drive_mems trajectory with a consumer-grade MEMS IMU (ADXL202E era),
# a roof antenna close to the IMU, 5 Hz GNSS with two 20 s outages.
# Key reference: docs/simulator.md#scenario-yaml
name: drive_consumer
seed: 2024
start_time_s: 100000.0          # GPS s of week of the initial state
initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 0.0, speed_m_s: 0.0}
imu: {rate_hz: 200, grade: legacy_consumer}
gnss:
  rate_hz: 5
  lever_arm_m: [0.20, 0.00, -0.80]   # antenna relative to the IMU, body FRD
  pos_std_m: [0.02, 0.02, 0.05]
  vel_std_m_s: [0.01, 0.01, 0.02]
  velocity: true
  outages_s: [[210, 230], [330, 350]]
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
