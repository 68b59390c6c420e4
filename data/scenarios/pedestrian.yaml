# 303 s walk with a handheld consumer-grade IMU (phone class, 100 Hz): 1.0-1.5 m/s
# with tight 90 deg turns in 2-3 s, a 2 Hz step vibration (3 cm vertical and
# 1-2 deg angular at 1.3 m/s), the device held 30 deg off the walking direction
# and swaying +-10 deg about it with a 12 s period (so its yaw offset runs
# 20-40 deg at 1.3 m/s, 17-43 deg with the 1 deg yaw vibration and at 1.5 m/s),
# step vibration and sway scaled with the speed (none while standing); 4 Hz RTK-like GNSS position and velocity, a 5 s static start, two
# 15 s outages. For estimators that must start without a known heading or mounting.
# Key reference: docs/simulator.md#scenario-yaml
name: pedestrian
seed: 7
start_time_s: 200000.0          # GPS s of week of the initial state
initial: {lat_deg: 30.5, lon_deg: 114.3, h_m: 20.0, yaw_deg: 0.0, speed_m_s: 0.0}
# Misalignment off, as in drive_mems.yaml (the estimators do not model it).
imu: {rate_hz: 100, grade: consumer, gyro_misalignment_std_deg: 0, accel_misalignment_std_deg: 0}
# IMU frame relative to the walker's frame (x along the path): 30 deg yaw plus the sway.
mounting: {rpy_deg: [0, 0, 30], yaw_sway_deg: 10, yaw_sway_period_s: 12, sway_speed_ref_m_s: 1.3}
vibration: {angular_deg: [2.0, 1.5, 1.0], angular_hz: 2, linear_m: [0, 0, 0.03], linear_hz: 2,
            speed_ref_m_s: 1.3}
gnss:
  rate_hz: 4
  lever_arm_m: [0.05, 0.0, -0.01]   # antenna relative to the IMU, IMU body axes
  pos_std_m: [0.02, 0.02, 0.05]
  vel_std_m_s: [0.02, 0.02, 0.04]
  velocity: true
  outages_s: [[100, 115], [200, 215]]
segments:
  - {type: static, duration_s: 5}                  # 0-5: standing
  - {type: accelerate, duration_s: 3, speed_m_s: 1.3}
  - {type: cruise, duration_s: 20}                 # -> 28 s
  - repeat: 5                                      # 28-298: five 54 s blocks
    segments:
      - {type: turn, duration_s: 2.5, angle_deg: 90}
      - {type: cruise, duration_s: 15}
      - {type: accelerate, duration_s: 3, speed_m_s: 1.5}
      - {type: cruise, duration_s: 10}
      - {type: turn, duration_s: 2, angle_deg: -90}
      - {type: cruise, duration_s: 8}
      - {type: accelerate, duration_s: 3, speed_m_s: 1.0}
      - {type: turn, duration_s: 3, angle_deg: 90}
      - {type: cruise, duration_s: 5}
      - {type: accelerate, duration_s: 2.5, speed_m_s: 1.3}
  - {type: stop, duration_s: 2}
  - {type: static, duration_s: 3}                  # -> 303 s
