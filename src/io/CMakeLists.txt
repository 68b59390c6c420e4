tandem_module(io SOURCES
  gnss_i2nav.cpp gps_time.cpp imu_reader.cpp pending_files.cpp rtklib_reader.cpp table_writer.cpp
  tail_rows.cpp text_file.cpp text_reader.cpp text_writer.cpp trajectory_io.cpp
  DEPS tandem::imu)
