# tandem_module(NAME SOURCES ... DEPS ...): one static library per module,
# public headers under include/tandem/<name>/, alias tandem::<name>.
function(tandem_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(tandem_${name} STATIC ${ARG_SOURCES})
  add_library(tandem::${name} ALIAS tandem_${name})
  target_include_directories(tandem_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(tandem_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(tandem_${name} PRIVATE -Wall -Wextra -Wpedantic)
  tandem_fat_lto(tandem_${name})
endfunction()

# With TANDEM_LTO_ACTIVE (CMakeLists.txt): compiles the target to fat LTO objects.
function(tandem_fat_lto target)
  if(TANDEM_LTO_ACTIVE)
    target_compile_options(${target} PRIVATE -flto=auto -ffat-lto-objects)
  endif()
endfunction()

# tandem_test(NAME SOURCES ... DEPS ... [LABELS ...]): a GoogleTest executable
# registered with gtest_discover_tests.
# With TANDEM_BUILD_SLOW_TESTS off a test labelled `slow` is not built (no target).
function(tandem_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if("slow" IN_LIST ARG_LABELS AND NOT TANDEM_BUILD_SLOW_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE TANDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(ARG_LABELS)
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
