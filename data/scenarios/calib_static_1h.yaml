# Static log for `tandem calib allan`: 1 h at 100 Hz, automotive (ADIS16465
# class) preset plus a flicker bias, at 45 N. ~8 s to generate and write (24 MB).
kind: static
name: calib_static_1h
seed: 21
start_time_s: 1000.0
site: {lat_deg: 45.0, h_m: 100.0}
imu: {rate_hz: 100, grade: automotive}
flicker: {gyro_deg_h: 1.0, accel_ug: 20.0, tau_lo_s: 1.0, tau_hi_s: 100000.0}
static:
  duration_s: 3600
  rpy_deg: [0.0, 0.0, 30.0]
