tandem_module(io SOURCES
  calib_io.cpp calib_io_allan.cpp calib_report_reader.cpp calib_scenario_config.cpp calib_truth_io.cpp
  config.cpp config_kfgins.cpp config_writer.cpp estimator_config.cpp gnss_i2nav.cpp gps_time.cpp
  imu_reader.cpp flat_document.cpp pending_files.cpp rtklib_reader.cpp scenario_config.cpp smoother_config.cpp calibrate_config.cpp calibration_config.cpp section_emitter.cpp table_writer.cpp
  text_file.cpp text_reader.cpp text_writer.cpp trajectory_io.cpp yaml_fields.cpp
  DEPS tandem::imu tandem::sim yaml-cpp)
