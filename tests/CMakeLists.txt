# One executable per test file, one ctest entry per executable.
#
# Labels choose where a test runs: every test runs in the release build; a test labelled
# `asan` is also built and run in the Asan (ASan+UBSan) build, one labelled `tsan` in the
# Tsan build. tools/test.sh builds only `saloam_tests_asan` / `saloam_tests_tsan` there.
#
# Tests find third-party data through SALOAM_DATA_DIR and the project's executables through
# SALOAM_BIN_DIR (both in the environment); tests/support/test_data.hpp reads them.

add_custom_target(saloam_tests_asan)
add_custom_target(saloam_tests_tsan)

# Usage: saloam_add_test(test_name SOURCES ... [LIBS ...] [LABELS asan tsan slow ...]
#                        [TIMEOUT seconds] [DEPENDS target ...] [SHARDS n])
# SHARDS n > 1 registers n ctest entries, test_name_0 ... (Google Test's sharding: each runs
# every n-th case), for an executable whose cases would otherwise hold one CPU while ctest's
# other job has finished the rest (test_pipeline under TSan took 154 s of a 155 s phase). Its
# cases must not share files or ports.
function(saloam_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT;SHARDS" "SOURCES;LIBS;LABELS;DEPENDS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LIBS} saloam_test_support GTest::gtest GTest::gtest_main)
  saloam_target_options(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(environment "SALOAM_DATA_DIR=${SALOAM_DATA_DIR};SALOAM_BIN_DIR=${CMAKE_BINARY_DIR}/bin;SALOAM_SOURCE_DIR=${PROJECT_SOURCE_DIR};SALOAM_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(NOT T_SHARDS OR T_SHARDS LESS 2)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "all;${T_LABELS}" TIMEOUT ${T_TIMEOUT} ENVIRONMENT "${environment}")
  else()
    math(EXPR last "${T_SHARDS} - 1")
    foreach(shard RANGE ${last})
      add_test(NAME ${name}_${shard} COMMAND ${name})
      set_tests_properties(${name}_${shard} PROPERTIES LABELS "all;${T_LABELS}" TIMEOUT ${T_TIMEOUT}
        ENVIRONMENT "${environment};GTEST_TOTAL_SHARDS=${T_SHARDS};GTEST_SHARD_INDEX=${shard}")
    endforeach()
  endif()
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  foreach(sanitizer asan tsan)
    if(sanitizer IN_LIST T_LABELS)
      add_dependencies(saloam_tests_${sanitizer} ${name})
      if(T_DEPENDS)
        add_dependencies(saloam_tests_${sanitizer} ${T_DEPENDS})
      endif()
    endif()
  endforeach()
endfunction()

# A Google Benchmark executable in build/bench/ (never run by ctest: figures go to BENCHMARK.md).
# Usage: saloam_add_benchmark(bench_name SOURCES ... [LIBS ...])
function(saloam_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE ${B_LIBS} saloam_test_support benchmark::benchmark)
  saloam_target_options(${name})
  saloam_link_allocator(${name})  # as the executables whose stages it times
endfunction()

# support/ (saloam_test_support) is added with the others; it defines no tests.
saloam_add_subdirectories()
