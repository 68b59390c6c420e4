tandem_test(sim_tests SOURCES
  free_inertial_truth_test.cpp gnss_sim_test.cpp imu_errors_test.cpp increments_test.cpp trajectory_test.cpp
  validation_test.cpp
  DEPS tandem::sim tandem::ins)

# The committed any-start scenarios, loaded from data/scenarios (needs io).
tandem_test(sim_scenario_tests SOURCES
  any_start_scenarios_test.cpp
  DEPS tandem::config tandem::sim)
