add_executable(bench_allan allan_bench.cpp)
target_link_libraries(bench_allan PRIVATE tandem::calib tandem::sim tandem::config)
target_compile_options(bench_allan PRIVATE -Wall -Wextra)
