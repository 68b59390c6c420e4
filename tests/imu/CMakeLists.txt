tandem_test(imu_tests SOURCES imu_conversion_test.cpp imu_model_test.cpp plausibility_test.cpp DEPS tandem::imu)
