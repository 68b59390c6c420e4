tandem_test(eval_tests SOURCES trajectory_error_test.cpp outages_test.cpp metrics_test.cpp outage_study_test.cpp
            kml_test.cpp report_test.cpp json_text_test.cpp gnss_track_test.cpp DEPS tandem::eval)
