tandem_test(ins_tests SOURCES strapdown_test.cpp alignment_test.cpp yaw_gsf_test.cpp recent_increments_test.cpp DEPS tandem::ins tandem::sim)
