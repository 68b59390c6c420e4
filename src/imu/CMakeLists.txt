tandem_module(imu SOURCES imu_conversion.cpp imu_model.cpp plausibility.cpp DEPS tandem::core)
