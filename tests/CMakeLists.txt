# SPDX-License-Identifier: MIT
find_package(Catch2 CONFIG REQUIRED)
include(Catch)

# Catch2 3 ships its own main; Catch2 2.13 (Debian 12) needs ours, compiled once.
if(TARGET Catch2::Catch2WithMain)
  add_library(nldyn_test_main INTERFACE)
  target_link_libraries(nldyn_test_main INTERFACE Catch2::Catch2WithMain)
else()
  add_library(nldyn_test_main STATIC support/catch_main.cpp)
  target_link_libraries(nldyn_test_main PUBLIC Catch2::Catch2)
endif()

find_package(Threads REQUIRED)

# Every test unit includes nldyn.hpp and Catch2: with NLDYN_TEST_PCH they are parsed once, into
# a precompiled header the test executables share (a tenth of the suite's build time).
option(NLDYN_TEST_PCH "Precompile nldyn.hpp and Catch2 once for all unit tests" ON)
if(NLDYN_TEST_PCH)
  add_library(nldyn_test_pch OBJECT support/precompiled.cpp)
  target_link_libraries(nldyn_test_pch PRIVATE nldyn::nldyn nldyn_test_main Threads::Threads)
  target_include_directories(nldyn_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  nldyn_set_warnings(nldyn_test_pch)
  target_precompile_headers(nldyn_test_pch PRIVATE <nldyn/nldyn.hpp> support/catch.hpp)
endif()

# nldyn_add_test(<name> <source>...): one test executable; ctest lists each of its cases.
function(nldyn_add_test name)
  add_executable(${name} ${ARGN})
  # Threads for all, so that every test compiles with the precompiled header's flags.
  target_link_libraries(${name} PRIVATE nldyn::nldyn nldyn_test_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  nldyn_set_warnings(${name})
  if(NLDYN_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM nldyn_test_pch)
  endif()
  catch_discover_tests(${name}
    TEST_PREFIX "${name}: "
    EXTRA_ARGS --warn NoAssertions
    PROPERTIES LABELS unit)
endfunction()

nldyn_add_test(core_test
  core/model_traits_test.cpp
  core/numeric_jacobian_test.cpp
  core/closed_system_test.cpp
  core/planar_equilibrium_type_test.cpp
  core/model_base_test.cpp
  core/model_parameters_test.cpp
  core/jacobian_check_test.cpp
  examples/double_pendulum_test.cpp)
# The double pendulum test checks the user model of examples/double_pendulum.hpp.
target_include_directories(core_test PRIVATE "${PROJECT_SOURCE_DIR}/examples")
nldyn_add_test(pendulum_test models/pendulum_test.cpp models/pendulum_parameters_test.cpp)
nldyn_add_test(tableau_test integrators/tableau_order_conditions_test.cpp)
nldyn_add_test(mass_spring_test
  models/mass_spring_test.cpp
  models/spring_laws_test.cpp
  models/friction_laws_test.cpp
  models/duffing_test.cpp
  models/mass_spring_parameters_test.cpp
  core/signals_test.cpp)
nldyn_add_test(fixed_step_test integrators/fixed_step_test.cpp
  integrators/closed_loop_stepper_test.cpp)
nldyn_add_test(adaptive_test integrators/adaptive_test.cpp integrators/step_sequence_test.cpp)
nldyn_add_test(events_test integrators/events_test.cpp)
nldyn_add_test(switched_integration_test integrators/switched_integration_test.cpp)
nldyn_add_test(no_allocation_test integrators/no_allocation_test.cpp)
nldyn_add_test(cart_pole_test models/cart_pole_test.cpp models/cart_pole_parameters_test.cpp)
nldyn_add_test(readme_test docs/readme_test.cpp)
nldyn_add_test(rosenbrock_test integrators/rosenbrock_test.cpp integrators/tr_bdf2_test.cpp
               integrators/stiff_jacobian_test.cpp)
nldyn_add_test(implicit_test integrators/implicit_test.cpp)
nldyn_add_test(structure_preserving_test integrators/structure_preserving_test.cpp)
nldyn_add_test(stiffness_detection_test integrators/stiffness_detection_test.cpp
               integrators/stiffness_switching_test.cpp)
nldyn_add_test(stiff_no_allocation_test integrators/stiff_no_allocation_test.cpp)
nldyn_add_test(discrete_test discrete/discretized_model_test.cpp
  discrete/forward_sensitivities_test.cpp discrete/stiff_sensitivities_test.cpp)
# Reliability (RELIABILITY.md): fault injection, exceptions from user code, extreme problems;
# built again under -ffast-math and -O3 -march=native (presets fast-math, o3-native).
nldyn_add_test(reliability_test
  reliability/fault_injection_test.cpp
  reliability/exceptions_test.cpp
  reliability/extreme_test.cpp)
# Concurrent integrations; the tsan preset builds and runs it under ThreadSanitizer.
nldyn_add_test(reliability_threads_test reliability/threads_test.cpp)
# Thread ensembles (include/nldyn/ensemble/).
nldyn_add_test(ensemble_test ensemble/ensemble_test.cpp)

# The batch layer (include/nldyn/batch), built when xsimd is found.
if(TARGET nldyn::batch)
  nldyn_add_test(batch_test batch/batch_test.cpp batch/batch_threads_test.cpp
                 batch/batch_step_jacobians_test.cpp batch/batch_domain_test.cpp
                 batch/rl_env_test.cpp)
  target_link_libraries(batch_test PRIVATE nldyn::batch)
  # The batch on a thread pool joins the concurrency tests, so that the tsan preset runs it.
  target_sources(reliability_threads_test PRIVATE reliability/batch_threads_test.cpp)
  target_link_libraries(reliability_threads_test PRIVATE nldyn::batch)
endif()

# The MPI layer (include/nldyn/parallel), built when MPI is found: one program run under
# `mpirun -np 1`, `mpirun -np 2` and as a plain binary (MPI's singleton init). It has its own
# main (MPI around Catch2), so it is registered as three tests, not case by case.
if(TARGET nldyn::mpi)
  add_executable(mpi_ensemble_test parallel/mpi_ensemble_test.cpp)
  target_link_libraries(mpi_ensemble_test PRIVATE nldyn::mpi Catch2::Catch2 Threads::Threads)
  target_include_directories(mpi_ensemble_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  nldyn_set_warnings(mpi_ensemble_test)
  nldyn_add_mpi_test(mpi_ensemble_test.plain 0 $<TARGET_FILE:mpi_ensemble_test>)
  nldyn_add_mpi_test(mpi_ensemble_test.np1 1 $<TARGET_FILE:mpi_ensemble_test>)
  nldyn_add_mpi_test(mpi_ensemble_test.np2 2 $<TARGET_FILE:mpi_ensemble_test>)
  # MPI without thread support: one thread per rank, rank 0 only serves.
  nldyn_add_mpi_test(mpi_ensemble_test.np2.thread_single 2 $<TARGET_FILE:mpi_ensemble_test>
                     --mpi-thread-single)
  set_tests_properties(mpi_ensemble_test.plain mpi_ensemble_test.np1 mpi_ensemble_test.np2
                       mpi_ensemble_test.np2.thread_single PROPERTIES LABELS "unit;mpi")
  # The round trip of a chunk request (BENCHMARKS.md section 10), smoke-run with 2 ranks.
  add_executable(mpi_chunk_latency parallel/mpi_chunk_latency.cpp)
  target_link_libraries(mpi_chunk_latency PRIVATE MPI::MPI_CXX)
  nldyn_set_warnings(mpi_chunk_latency)
  nldyn_add_mpi_test(mpi_chunk_latency.np2 2 $<TARGET_FILE:mpi_chunk_latency> 200)
  set_tests_properties(mpi_chunk_latency.np2 PROPERTIES LABELS "unit;mpi")
  # The MPI examples' cost per member and its spread (BENCHMARKS.md section 10); not a test,
  # and not built by default: `cmake --build <Release dir> --target sweep_member_cost`.
  add_executable(sweep_member_cost EXCLUDE_FROM_ALL parallel/sweep_member_cost.cpp)
  target_link_libraries(sweep_member_cost PRIVATE nldyn::nldyn)
  target_include_directories(sweep_member_cost PRIVATE "${PROJECT_SOURCE_DIR}/examples")
  nldyn_set_warnings(sweep_member_cost)
endif()

# Boost.Odeint interop (include/nldyn/interop/odeint.hpp), built when Boost's headers are found.
find_package(Boost 1.70 CONFIG QUIET)
if(Boost_FOUND)
  nldyn_add_test(odeint_interop_test interop/odeint_test.cpp)
  target_link_libraries(odeint_interop_test PRIVATE Boost::headers)
endif()

# The headers under an application's flags: -O2 -Werror with every warning GCC enables at -O2,
# -Wmaybe-uninitialized included (the test targets above turn that one off for Eigen's sake).
if(NOT MSVC)
  add_library(nldyn_user_flags_check OBJECT flags/user_flags_check.cpp)
  target_link_libraries(nldyn_user_flags_check PRIVATE nldyn::nldyn)
  target_compile_options(nldyn_user_flags_check PRIVATE
    -O2 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
endif()

# Every public header compiles on its own (one generated translation unit per header).
option(NLDYN_CHECK_HEADERS "Compile every public header on its own" ON)
if(NLDYN_CHECK_HEADERS)
  file(GLOB_RECURSE nldyn_public_headers RELATIVE "${PROJECT_SOURCE_DIR}/include"
    CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/nldyn/*.hpp")
  if(NOT TARGET nldyn::batch)  # the batch layer's headers need xsimd
    list(FILTER nldyn_public_headers EXCLUDE REGEX "^nldyn/(batch|rl)(/|\\.hpp$)")
  endif()
  if(NOT TARGET nldyn::mpi)  # the MPI layer's headers need mpi.h
    list(FILTER nldyn_public_headers EXCLUDE REGEX "^nldyn/(parallel/|mpi\\.hpp$)")
  endif()
  set(self_contained_sources "")
  foreach(header IN LISTS nldyn_public_headers)
    string(MAKE_C_IDENTIFIER "${header}" stem)
    set(source "${CMAKE_CURRENT_BINARY_DIR}/self_contained/${stem}.cpp")
    file(CONFIGURE OUTPUT "${source}" CONTENT "#include <${header}>\n")
    list(APPEND self_contained_sources "${source}")
  endforeach()
  add_library(nldyn_self_contained_headers OBJECT ${self_contained_sources})
  target_link_libraries(nldyn_self_contained_headers PRIVATE nldyn::nldyn)
  if(TARGET nldyn::batch)
    target_link_libraries(nldyn_self_contained_headers PRIVATE nldyn::batch)
  endif()
  if(TARGET nldyn::mpi)
    target_link_libraries(nldyn_self_contained_headers PRIVATE nldyn::mpi)
  endif()
  nldyn_set_warnings(nldyn_self_contained_headers)
endif()

add_subdirectory(package)
nldyn_add_test(stiff_test integrators/bdf_test.cpp integrators/radau_test.cpp integrators/rodas5p_test.cpp
               integrators/falling_stiffness_test.cpp
               integrators/stiff_test_set_test.cpp)
if(NOT NLDYN_BUILD_FUZZERS)
  add_subdirectory(fuzz)  # the corpus replays
endif()
