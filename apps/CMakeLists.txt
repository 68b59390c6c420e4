# Thin wiring only: argument parsing in tandem_main.cpp (the one file that
# includes CLI11), commands in commands/ (no algorithms).
add_library(tandem_apps_lib STATIC
  commands/inputs.cpp commands/output_paths.cpp commands/run_command.cpp
  commands/sim_command.cpp commands/sim_calibration_command.cpp commands/eval_command.cpp
  commands/estimate_columns.cpp commands/estimate_stream.cpp commands/filter_estimators.cpp
  commands/compare_estimators.cpp commands/compare_command.cpp commands/compare_outputs.cpp
  commands/compare_progress.cpp commands/outage_study_command.cpp commands/outage_study_outputs.cpp
  commands/outage_shard_files.cpp commands/outage_merge.cpp
  commands/calib_command.cpp commands/smoother_estimators.cpp commands/calibration_outputs.cpp
  commands/python_script.cpp)
target_include_directories(tandem_apps_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tandem_apps_lib PUBLIC tandem::ekf tandem::smoother tandem::config tandem::sim tandem::eval
                                             tandem::calib)
target_compile_options(tandem_apps_lib PRIVATE -Wall -Wextra)
tandem_fat_lto(tandem_apps_lib)
# Where the CLI finds scripts/plot_*.py (TANDEM_SCRIPTS_DIR in the environment overrides it).
target_compile_definitions(tandem_apps_lib PRIVATE TANDEM_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
target_link_libraries(tandem_apps_lib PUBLIC Threads::Threads)
add_executable(tandem tandem_main.cpp)
target_link_libraries(tandem PRIVATE tandem_apps_lib CLI11::CLI11)
target_compile_options(tandem PRIVATE -Wall -Wextra)
if(TANDEM_LTO_ACTIVE)
  target_compile_options(tandem PRIVATE -flto=auto)
  target_link_options(tandem PRIVATE -flto=auto)
endif()
if(TANDEM_STATIC_DEPS_ACTIVE)
  # cmake/TandemStaticDeps.cmake: the third-party archives, libstdc++ and libgcc linked in (start-up).
  set_target_properties(tandem PROPERTIES TANDEM_STATIC_DEPS ON)
  target_link_options(tandem PRIVATE -static-libstdc++ -static-libgcc)
endif()
