tandem_module(ekf SOURCES calibration_states.cpp process_model.cpp covariance_propagation.cpp gnss_measurement.cpp ekf.cpp filter_run.cpp rts.cpp rts_smooth.cpp DEPS tandem::ins)
