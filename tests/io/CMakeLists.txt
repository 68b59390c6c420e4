tandem_test(io_tests SOURCES
  calib_scenario_config_test.cpp config_test.cpp estimator_config_test.cpp fuzz_findings_test.cpp
  gnss_reader_test.cpp hostile_input_test.cpp imu_reader_test.cpp scenario_config_test.cpp
  text_reader_test.cpp text_writer_test.cpp trajectory_io_test.cpp flat_document_test.cpp
  DEPS tandem::io)
