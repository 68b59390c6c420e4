tandem_module(ins SOURCES strapdown.cpp free_inertial.cpp alignment.cpp alignment_detail.cpp heading_alignment.cpp yaw_gsf.cpp static_detector.cpp error_state.cpp DEPS tandem::geodesy tandem::imu)
