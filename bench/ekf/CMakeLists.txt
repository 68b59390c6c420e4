add_executable(bench_ekf ekf_bench.cpp)
target_link_libraries(bench_ekf PRIVATE tandem::ekf tandem::sim tandem::config benchmark::benchmark)
target_include_directories(bench_ekf PRIVATE ${CMAKE_SOURCE_DIR}/tests/ekf)
target_compile_definitions(bench_ekf PRIVATE TANDEM_BINARY="$<TARGET_FILE:tandem>")
add_dependencies(bench_ekf tandem)

add_executable(bench_rts rts_bench.cpp)
target_link_libraries(bench_rts PRIVATE tandem::ekf tandem::sim benchmark::benchmark)
target_include_directories(bench_rts PRIVATE ${CMAKE_SOURCE_DIR}/tests/ekf)

# `tandem run -e ekf` against `-e ekf,rts` end to end: wall, peak memory, forward and backward time.
add_executable(bench_rts_run rts_run_bench.cpp)
target_compile_definitions(bench_rts_run PRIVATE TANDEM_BINARY="$<TARGET_FILE:tandem>")
add_dependencies(bench_rts_run tandem)
