tandem_test(core_tests SOURCES rotation_test.cpp time_test.cpp result_test.cpp chi2_test.cpp parallel_for_test.cpp chunked_store_test.cpp DEPS tandem::core)
