# SPDX-License-Identifier: MIT
# The fuzz harnesses. Each harness is one LLVMFuzzerTestOneInput; it is built two ways:
#   - as a libFuzzer binary (NLDYN_BUILD_FUZZERS, Clang: -fsanitize=fuzzer,address,undefined;
#     the `fuzz` preset), run by .ci/run for a bounded time from its committed corpus;
#   - with any compiler as `<harness>_replay`, which runs the committed corpus through the
#     harness once, as an ordinary test of the normal suite.
set(nldyn_fuzz_harnesses
  model_construction
  model_evaluation
  integrate
  events
  switched
  discrete
  ensemble)
# The batch layer's harness needs xsimd (nldyn::batch).
if(TARGET nldyn::batch)
  list(APPEND nldyn_fuzz_harnesses batch)
endif()
find_package(Threads REQUIRED)

foreach(harness IN LISTS nldyn_fuzz_harnesses)
  set(source "${CMAKE_CURRENT_SOURCE_DIR}/${harness}_fuzz.cpp")
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness}")
  if(NLDYN_BUILD_FUZZERS)
    add_executable(${harness}_fuzzer ${source})
    target_compile_options(${harness}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined
                                                     -fno-sanitize-recover=all)
    target_link_options(${harness}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    # No absolute paths in __FILE__ and the debug information, so that a seeded run depends less
    # on the checkout's path (clang 14 still names lambdas by full path in UBSan's type data).
    target_compile_options(${harness}_fuzzer PRIVATE
                           "-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=")
    set(target ${harness}_fuzzer)
  else()
    add_executable(${harness}_replay ${source} "${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp")
    add_test(NAME "fuzz corpus replay: ${harness}" COMMAND ${harness}_replay "${corpus}")
    set_tests_properties("fuzz corpus replay: ${harness}" PROPERTIES LABELS "unit;fuzz")
    set(target ${harness}_replay)
  endif()
  target_link_libraries(${target} PRIVATE nldyn::nldyn Threads::Threads)
  if(harness STREQUAL "batch")
    target_link_libraries(${target} PRIVATE nldyn::batch)
  endif()
  target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  nldyn_set_warnings(${target})
endforeach()
