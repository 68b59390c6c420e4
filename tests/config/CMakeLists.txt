tandem_test(config_tests SOURCES
  calib_scenario_config_test.cpp config_test.cpp estimator_config_test.cpp scenario_config_test.cpp
  flat_document_test.cpp
  DEPS tandem::config)
