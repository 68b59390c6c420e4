tandem_module(factors SOURCES nav_block.cpp manifolds.cpp imu_factor.cpp sensor_process_factor.cpp gnss_factors.cpp
              linear_prior.cpp imu_factor_autodiff.cpp nhc_factor.cpp interval_motion.cpp
              zero_motion_factor.cpp gnss_calibration_factors.cpp DEPS tandem::preint tandem::geodesy Ceres::ceres)
