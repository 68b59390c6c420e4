#!/usr/bin/env python3
"""Converts the comma2k19 Example_1 arrays (../../../shared/data/comma_highway, as shipped with Tandem's
shared material) into Tandem's formats, without changing any measured value:
  imu.csv    IMU rates CSV (docs/formats.md): GPS time of week, raw gyro fwd/right/down [rad/s],
             accel fwd/right/down [m/s^2] (body FRD = the device's fwd/right/down axes);
  gnss.txt   i2Nav GNSS text, 7 columns: the fix at its ARRIVAL time (t_boot), lat, lon, altitude, and a
             chosen std of 0.5 / 0.5 / 1.0 m (the receiver gives none);
  truth.csv  Tandem trajectory CSV of comma's post-processed pose (the camera's, not the IMU's).
Clock: GPS TOW = t_boot + 357697.849502 s (week 2012), from ref_pose.csv.
Usage: python3 convert.py SRC_DIR   (writes into the current directory)"""
import math
import sys

OFFSET = 357697.849502
A, F = 6378137.0, 1.0 / 298.257223563
E2 = F * (2 - F)


def rows(path):
    with open(path) as f:
        return [[float(x) for x in line.split(",")] for line in f if line.strip() and not line.startswith("#")]


def geodetic(x, y, z):
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1 - E2))
    for _ in range(10):
        n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        lat = math.atan2(z, p * (1 - E2 * n / (n + h)))
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return lat, lon, p / math.cos(lat) - n


def r_n_e(lat, lon):  # rows: N, E, D in ECEF
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return [[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]]


def quat_matrix(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def main(src):
    with open("imu.csv", "w") as f:
        f.write("time_gps_sow_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2\n")
        for r in rows(src + "/imu.csv"):
            f.write("%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n" % (r[0] + OFFSET, *r[1:7]))
    with open("gnss.txt", "w") as f:
        for r in rows(src + "/gnss_ublox.csv"):
            f.write("%.6f %.9f %.9f %.3f 0.5 0.5 1.0\n" % (r[0] + OFFSET, r[1], r[2], r[5]))
    with open("truth.csv", "w") as f:
        f.write("time_s,lat_deg,lon_deg,h_m,vn_m_s,ve_m_s,vd_m_s,roll_deg,pitch_deg,yaw_deg\n")
        for r in rows(src + "/ref_pose.csv"):
            lat, lon, h = geodetic(*r[3:6])
            m = r_n_e(lat, lon)
            v = [sum(m[i][k] * r[6 + k] for k in range(3)) for i in range(3)]
            # R(q) maps camera-frame coordinates to ECEF (R_e_c; the other reading gives 36 deg of roll
            # on a highway, this one 1.7 deg roll and a yaw within 1 deg of the fix's bearing): R_n_c = R_n_e R(q).
            c = mul(m, quat_matrix(*r[9:13]))
            roll = math.atan2(c[2][1], c[2][2])
            pitch = -math.asin(max(-1.0, min(1.0, c[2][0])))
            yaw = math.atan2(c[1][0], c[0][0])
            f.write("%.6f,%.11f,%.11f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f\n" % (
                r[2], math.degrees(lat), math.degrees(lon), h, *v,
                math.degrees(roll), math.degrees(pitch), math.degrees(yaw)))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "../../../shared/data/comma_highway")
