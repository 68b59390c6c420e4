# libFuzzer targets, one per io reader or parser (docs/fuzzing.md). Built only
# with -DTANDEM_FUZZ=ON and clang++; run them with scripts/fuzz.
set(TANDEM_FUZZ_TARGETS
  imu_rates_csv_fuzz imu_increments_fuzz gnss_i2nav_fuzz gnss_rtklib_fuzz
  trajectory_nav_fuzz trajectory_csv_fuzz run_config_fuzz scenario_fuzz
  calib_scenario_fuzz calib_report_fuzz)
add_custom_target(tandem_fuzz)
foreach(name ${TANDEM_FUZZ_TARGETS})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tandem::config)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(tandem_fuzz ${name})
endforeach()
