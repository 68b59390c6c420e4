# Six-position static test for `tandem calib multi-position`: 60 s per
# position, 5 s turns between them, 100 Hz, automotive preset with a given
# accelerometer bias.
kind: multi_position
name: calib_six_position
seed: 23
site: {lat_deg: 45.0, h_m: 100.0}
imu:
  rate_hz: 100
  grade: automotive
  accel_bias_ug: [3000, -2000, 4500]
multi_position:
  positions: [xup, xdown, yup, ydown, zup, zdown]
  yaw_deg: 0
  hold_s: 60
  transition_s: 5
