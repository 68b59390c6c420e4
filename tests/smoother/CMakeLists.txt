tandem_test(smoother_tests SOURCES batch_vs_rts_test.cpp batch_covariance_test.cpp window_health_test.cpp smoother_config_test.cpp
            cached_cost_test.cpp window_solve_every_test.cpp window_heading_fix_test.cpp lagged_rows_test.cpp window_reproducible_test.cpp
            window_newton_stop_test.cpp
            calibration_sim_test.cpp calibration_config_test.cpp
            DEPS tandem::smoother tandem::sim tandem::eval tandem::config)
tandem_test(smoother_sim_tests SOURCES outage_sim_test.cpp seed_study_test.cpp peer_gnss_test.cpp
            calibration_slow_test.cpp
            DEPS tandem::smoother tandem::sim tandem::eval LABELS slow)
# The CLI wiring end to end (apps/commands/smoother_estimators.cpp, part of tandem_apps_lib).
if(TARGET tandem_apps_lib)
  tandem_test(smoother_app_tests SOURCES smoother_app_test.cpp calibration_app_test.cpp
              DEPS tandem_apps_lib tandem::smoother tandem::config)
  tandem_test(calibration_drive_tests SOURCES calibration_drive_test.cpp
              DEPS tandem_apps_lib tandem::smoother tandem::config LABELS slow)
endif()
