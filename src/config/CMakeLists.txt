tandem_module(config SOURCES
  calib_io.cpp calib_io_allan.cpp calib_report_reader.cpp calib_scenario_config.cpp calib_truth_io.cpp
  calibrate_config.cpp calibration_config.cpp config.cpp config_kfgins.cpp config_writer.cpp estimator_config.cpp
  flat_document.cpp scenario_config.cpp section_emitter.cpp smoother_config.cpp yaml_fields.cpp
  DEPS tandem::io tandem::sim ${TANDEM_YAML_CPP})
