# Three-axis rate-table sequence for `tandem calib rate-table`: each sensor
# axis down along the table axis in turn, 8 rates of 40 s, at 100 Hz.
kind: rate_table
name: calib_rate_table
seed: 22
site: {lat_deg: 45.0, h_m: 100.0}
imu:
  rate_hz: 100
  grade: automotive
  gyro_scale_ppm: [800, -1200, 400]
  gyro_misalignment_mrad: [[0, 0.5, -0.3], [0.2, 0, 0.4], [-0.6, 0.1, 0]]
rate_table:
  axes: [x, y, z]
  rates_deg_s: [10, -10, 50, -50, 100, -100, 300, -300]
  table_axis: down
  segment_s: 40
  ramp_s: 2
  lead_s: 10
  remount_s: 10
