# 600 s urban-style drive with an automotive-grade MEMS IMU (ADIS16465 class),
# 1 Hz RTK-like GNSS with two 60 s outages, both during manoeuvres.
# Key reference: docs/simulator.md#scenario-yaml
name: drive_mems
seed: 42
start_time_s: 100000.0          # GPS s of week of the initial state
initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 0.0, speed_m_s: 0.0}
# Misalignment off: the 21-state filter and the smoother carry biases and scale factors, not axis
# misalignment (as the peers' models). With the preset's 0.05 deg the gyro cross-coupling tilts the
# solution by ~0.08 deg per 90 deg turn and NEES of rts/batch rises to 28 (docs/ekf.md#what-is-not-modelled).
imu: {rate_hz: 200, grade: automotive, gyro_misalignment_std_deg: 0, accel_misalignment_std_deg: 0}
gnss:
  rate_hz: 1
  lever_arm_m: [1.72, 0.30, -1.49]   # antenna relative to the IMU, body FRD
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
