tandem_test(apps_tests SOURCES cli_test.cpp compare_test.cpp bad_input_test.cpp cli_process_test.cpp
            outage_shards_test.cpp config_once_test.cpp summary_test.cpp python_script_test.cpp
            DEPS tandem_apps_lib)
# Its own binary: it replaces operator new to count allocations.
tandem_test(apps_stream_tests SOURCES estimate_stream_test.cpp DEPS tandem_apps_lib)
# The process-level tests run the executable itself.
add_dependencies(apps_tests tandem)
target_compile_definitions(apps_tests PRIVATE TANDEM_CLI="$<TARGET_FILE:tandem>")
