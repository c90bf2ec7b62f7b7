# libFuzzer targets for the readers (scene, MPS, TSPLIB, footprints), built when
# SCANPLAN_BUILD_FUZZERS is on (clang only); each runs as a bounded CTest test (label fuzz).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SCANPLAN_BUILD_FUZZERS needs clang (configure with CXX=clang++): libFuzzer comes with clang")
endif()
set(SCANPLAN_FUZZ_SECONDS 30 CACHE STRING "Length in seconds of each bounded fuzz run (the CTest tests labelled fuzz)")
set(_scanplan_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

foreach(target scene mps tsplib footprints)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE ${_scanplan_fuzz_flags})
  target_link_options(fuzz_${target} PRIVATE ${_scanplan_fuzz_flags})
  if(target STREQUAL "scene" OR target STREQUAL "footprints")
    target_link_libraries(fuzz_${target} PRIVATE scanplan::survey_io)
  else()
    target_link_libraries(fuzz_${target} PRIVATE scanplan::io)
  endif()
  # New inputs go to the build tree; the seeds in the source tree are only read.
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  file(MAKE_DIRECTORY ${_work})
  add_test(NAME fuzz.${target}
    COMMAND fuzz_${target} -max_total_time=${SCANPLAN_FUZZ_SECONDS} -timeout=20 -rss_limit_mb=2048
            -max_len=8192 -print_final_stats=1 -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/finding_${target}-
            ${_work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  math(EXPR _timeout "${SCANPLAN_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT ${_timeout}
    ENVIRONMENT "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${PROJECT_SOURCE_DIR}/tests/ubsan.supp;ASAN_OPTIONS=detect_leaks=1")
endforeach()
