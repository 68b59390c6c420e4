tandem_test(factors_tests SOURCES manifold_test.cpp factors_test.cpp zero_motion_test.cpp gnss_calibration_test.cpp
            DEPS tandem::factors tandem::ekf tandem::sim GTest::gmock)
