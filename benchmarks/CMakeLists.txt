# SPDX-License-Identifier: MIT
# nldyn's benchmarks against its peers (issue 8). Google Benchmark is required; each peer is
# optional and its cases are compiled only when it is found:
#   Boost headers (Boost.Odeint, Boost.Math)  -> odeint cases, exact pendulum solution
#   SUNDIALS (CVODE)                          -> CVODE cases of the stiff benchmark
#   SUNDIALS (CVODES)                         -> the forward-sensitivity benchmark
# Every benchmark binary is also a ctest smoke test (label `benchmark`) run with tiny iteration
# counts, so CI compiles and runs them without timing anything. benchmarks/run.sh does the
# timed runs. With NLDYN_BUILD_GATE alone, only the instruction-gate kernels are built.

# The kernels of instruction_gate.sh: nldyn only, the same binary whichever peers are found.
add_executable(nldyn_gate_kernels gate_kernels.cpp)
target_link_libraries(nldyn_gate_kernels PRIVATE nldyn::nldyn)
nldyn_set_warnings(nldyn_gate_kernels)
# The same kernels in a unit that instantiates every method (instruction_gate.sh --many-methods).
add_executable(nldyn_gate_kernels_many_methods gate_kernels.cpp)
target_link_libraries(nldyn_gate_kernels_many_methods PRIVATE nldyn::nldyn)
target_compile_definitions(nldyn_gate_kernels_many_methods PRIVATE NLDYN_GATE_MANY_METHODS=1)
nldyn_set_warnings(nldyn_gate_kernels_many_methods)
enable_testing()
add_test(NAME nldyn_gate_kernels COMMAND nldyn_gate_kernels rodas4_stiff 1)
set_tests_properties(nldyn_gate_kernels PROPERTIES LABELS benchmark)
if(NOT NLDYN_BUILD_BENCHMARKS)
  return()
endif()

find_package(benchmark CONFIG REQUIRED)
find_package(Boost 1.70 CONFIG QUIET)
if(NOT Boost_FOUND)
  find_package(Boost 1.70 QUIET)  # FindBoost, for installs without BoostConfig.cmake
endif()
find_package(SUNDIALS CONFIG QUIET)
find_package(Threads REQUIRED)

message(STATUS "nldyn benchmarks: Google Benchmark ${benchmark_VERSION}, "
               "Boost ${Boost_VERSION} (found: ${Boost_FOUND}), "
               "SUNDIALS ${SUNDIALS_VERSION} (found: ${SUNDIALS_FOUND})")

# Arguments that make a benchmark binary run every case once or twice, quickly: a smoke test.
# (Google Benchmark 1.7 takes --benchmark_min_time in seconds as a plain number.)
set(NLDYN_BENCHMARK_SMOKE_ARGS --benchmark_min_time=0.000001 --benchmark_repetitions=1)

function(nldyn_add_benchmark name)
  cmake_parse_arguments(ARG "NO_SMOKE_TEST;NOT_GOOGLE_BENCHMARK" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE nldyn::nldyn ${ARG_LIBRARIES})
  if(NOT ARG_NOT_GOOGLE_BENCHMARK)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  if(Boost_FOUND)
    target_link_libraries(${name} PRIVATE Boost::headers)
    target_compile_definitions(${name} PRIVATE NLDYN_BENCH_HAVE_ODEINT=1 NLDYN_BENCH_HAVE_BOOST_MATH=1)
  endif()
  nldyn_set_warnings(${name})
  if(NOT ARG_NO_SMOKE_TEST)
    add_test(NAME ${name} COMMAND ${name} ${NLDYN_BENCHMARK_SMOKE_ARGS})
    set_tests_properties(${name} PROPERTIES LABELS benchmark)
  endif()
endfunction()

# The fastest scalar plain RK4 loop: benchmark_support.hpp's plain loop compiled without the
# loop and SLP vectorisers (g++ -O2 -march=native packs the cart-pole's state into ymm
# registers, which makes that loop slower). Compiled once, linked where it is timed or counted.
add_library(nldyn_bench_plain_scalar OBJECT plain_scalar_rk4.cpp)
target_link_libraries(nldyn_bench_plain_scalar PRIVATE nldyn::nldyn)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nldyn_bench_plain_scalar PRIVATE -fno-tree-vectorize -fno-tree-slp-vectorize)
elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(nldyn_bench_plain_scalar PRIVATE -fno-vectorize -fno-slp-vectorize)
endif()
nldyn_set_warnings(nldyn_bench_plain_scalar)

nldyn_add_benchmark(nldyn_model_evaluation_benchmark SOURCES model_evaluation_benchmark.cpp)
nldyn_add_benchmark(nldyn_fixed_step_benchmark SOURCES fixed_step_benchmark.cpp
                    LIBRARIES nldyn_bench_plain_scalar)
# The same cases in a unit that also instantiates every method on both models (issue 24):
# run.sh times both builds, report.py gives many-methods / own unit per case.
nldyn_add_benchmark(nldyn_fixed_step_benchmark_many_methods SOURCES fixed_step_benchmark.cpp
                    LIBRARIES nldyn_bench_plain_scalar)
target_compile_definitions(nldyn_fixed_step_benchmark_many_methods PRIVATE NLDYN_BENCH_MANY_METHODS=1)
nldyn_add_benchmark(nldyn_allocation_benchmark SOURCES allocation_benchmark.cpp)
nldyn_add_benchmark(nldyn_discrete_benchmark SOURCES discrete_benchmark.cpp)
nldyn_add_benchmark(nldyn_ensemble_benchmark SOURCES ensemble_benchmark.cpp
                    LIBRARIES Threads::Threads)
# The exact pendulum solution needs Boost.Math's Jacobi elliptic functions.
if(Boost_FOUND)
  nldyn_add_benchmark(nldyn_adaptive_benchmark SOURCES adaptive_benchmark.cpp)
  nldyn_add_benchmark(nldyn_adaptive_benchmark_many_methods SOURCES adaptive_benchmark.cpp)
  target_compile_definitions(nldyn_adaptive_benchmark_many_methods PRIVATE NLDYN_BENCH_MANY_METHODS=1)
  # Controller settings against the work-precision targets (counts, not times).
  nldyn_add_benchmark(nldyn_controller_sweep SOURCES controller_sweep.cpp NO_SMOKE_TEST
                      NOT_GOOGLE_BENCHMARK)
  add_test(NAME nldyn_controller_sweep_dp5_grid COMMAND nldyn_controller_sweep dp5-grid --quick)
  add_test(NAME nldyn_controller_sweep_pi_gain COMMAND nldyn_controller_sweep pi-gain --quick)
  set_tests_properties(nldyn_controller_sweep_dp5_grid nldyn_controller_sweep_pi_gain
                       PROPERTIES LABELS benchmark)
else()
  message(STATUS "nldyn benchmarks: Boost not found, skipping the adaptive work-precision benchmark")
endif()
nldyn_add_benchmark(nldyn_stiff_benchmark SOURCES stiff_benchmark.cpp)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvode_shared)
  target_link_libraries(nldyn_stiff_benchmark PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                                                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
  target_compile_definitions(nldyn_stiff_benchmark PRIVATE NLDYN_BENCH_HAVE_CVODE=1)
endif()
# Forward sensitivities against CVODES (its own binary: cvode and cvodes define the same names).
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvodes_shared)
  nldyn_add_benchmark(nldyn_sensitivity_benchmark SOURCES sensitivity_benchmark.cpp
                      LIBRARIES SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                                SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
                                SUNDIALS::sunnonlinsolfixedpoint_shared)
  target_compile_definitions(nldyn_sensitivity_benchmark PRIVATE NLDYN_BENCH_HAVE_CVODES=1)
else()
  message(STATUS "nldyn benchmarks: CVODES not found, skipping the sensitivity benchmark")
endif()

# Work-precision tables on the stiff test set (counts, not times), nldyn against CVODE.
nldyn_add_benchmark(nldyn_stiff_test_set SOURCES stiff_test_set.cpp NO_SMOKE_TEST
                    NOT_GOOGLE_BENCHMARK)
target_include_directories(nldyn_stiff_test_set PRIVATE ${PROJECT_SOURCE_DIR}/tests)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvode_shared)
  target_link_libraries(nldyn_stiff_test_set PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                                                     SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
  target_compile_definitions(nldyn_stiff_test_set PRIVATE NLDYN_BENCH_HAVE_CVODE=1)
endif()
add_test(NAME nldyn_stiff_test_set COMMAND nldyn_stiff_test_set --quick)
set_tests_properties(nldyn_stiff_test_set PROPERTIES LABELS benchmark)

# Changing stiffness: each stiff method's worst error on a falling and a window profile (counts).
nldyn_add_benchmark(nldyn_stiffness_window SOURCES stiffness_window.cpp NO_SMOKE_TEST
                    NOT_GOOGLE_BENCHMARK)
target_include_directories(nldyn_stiffness_window PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME nldyn_stiffness_window COMMAND nldyn_stiffness_window)
set_tests_properties(nldyn_stiffness_window PROPERTIES LABELS benchmark)

# The kernels that callgrind.sh counts instructions of; smoke-tested with a few steps.
nldyn_add_benchmark(nldyn_rk4_kernels SOURCES rk4_kernels.cpp NO_SMOKE_TEST NOT_GOOGLE_BENCHMARK
                    LIBRARIES nldyn_bench_plain_scalar)
add_test(NAME nldyn_rk4_kernels COMMAND nldyn_rk4_kernels pendulum_nldyn 100)
set_tests_properties(nldyn_rk4_kernels PROPERTIES LABELS benchmark)

# Many systems at once (include/nldyn/batch, nldyn/rl), built when xsimd is found; libmvec (glibc's
# vector math) for the sin/cos comparison.
if(TARGET nldyn::batch)
  nldyn_add_benchmark(nldyn_batch_benchmark SOURCES batch_benchmark.cpp
                      LIBRARIES nldyn::batch Threads::Threads)
  find_library(NLDYN_LIBMVEC mvec)
  if(NLDYN_LIBMVEC)
    target_link_libraries(nldyn_batch_benchmark PRIVATE ${NLDYN_LIBMVEC})
  else()
    target_compile_definitions(nldyn_batch_benchmark PRIVATE NLDYN_BENCH_NO_LIBMVEC=1)
  endif()
endif()
