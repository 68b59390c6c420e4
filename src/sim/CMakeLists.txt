tandem_module(sim SOURCES
  calibration_logs.cpp gnss_sim.cpp imu_errors.cpp random.cpp scenario_validation.cpp simulator.cpp
  trajectory.cpp truth_integrator.cpp
  DEPS tandem::geodesy tandem::imu)
