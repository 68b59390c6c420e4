# Default (unit) suite: under a minute in Release. Long runs carry the label
# `slow` (ctest -L slow).
tandem_test(calib_tests
  SOURCES allan_test.cpp allan_fit_test.cpp rate_table_test.cpp multi_position_test.cpp
          calibration_logs_test.cpp calib_io_test.cpp drive_smoke_test.cpp
  DEPS tandem::calib tandem::sim tandem::config)

tandem_test(calib_slow_tests
  SOURCES allan_slow_test.cpp
  DEPS tandem::calib tandem::sim tandem::config
  LABELS slow)

# The `tandem calib` wiring (apps/commands/calib_command.cpp, part of tandem_apps_lib).
tandem_test(calib_command_tests SOURCES calib_command_test.cpp DEPS tandem_apps_lib tandem::calib tandem::sim tandem::config)

# `tandem sim` -> `tandem calib` through the executable (the command lines as printed).
tandem_test(calib_sim_tests SOURCES sim_calib_test.cpp DEPS yaml-cpp)
tandem_test(calib_sim_slow_tests SOURCES sim_calib_slow_test.cpp DEPS yaml-cpp LABELS slow)
foreach(t calib_sim_tests calib_sim_slow_tests)
  if(NOT TARGET ${t})
    continue()
  endif()
  add_dependencies(${t} tandem)
  target_compile_definitions(${t} PRIVATE TANDEM_EXECUTABLE="$<TARGET_FILE:tandem>")
endforeach()

# Issue 6: the calibrated noise model in a run config gives a consistent filter
# (Monte Carlo NEES); the run path of `tandem run` from tandem_apps_lib.
tandem_test(calib_nees_slow_tests SOURCES calibrated_noise_nees_test.cpp
  DEPS tandem_apps_lib yaml-cpp LABELS slow)
if(TARGET calib_nees_slow_tests)
  add_dependencies(calib_nees_slow_tests tandem)
  target_compile_definitions(calib_nees_slow_tests PRIVATE TANDEM_EXECUTABLE="$<TARGET_FILE:tandem>")
endif()
