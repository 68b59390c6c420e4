tandem_test(io_tests SOURCES
  fuzz_findings_test.cpp gnss_reader_test.cpp hostile_input_test.cpp imu_reader_test.cpp
  text_reader_test.cpp text_writer_test.cpp trajectory_io_test.cpp
  DEPS tandem::io tandem::config)
