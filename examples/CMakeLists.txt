# SPDX-License-Identifier: MIT
# Each example runs in ctest into a fresh directory; a second test checks that its CSV output
# is complete and physically sane (check_output.py).
find_package(Python3 COMPONENTS Interpreter)

set(NLDYN_EXAMPLE_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/output")

function(nldyn_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE nldyn::nldyn)
  nldyn_set_warnings(${name})
  set(out "${NLDYN_EXAMPLE_OUTPUT_DIR}/${name}")
  add_test(NAME example.${name}.prepare
    COMMAND "${CMAKE_COMMAND}" -DDIR=${out} -P "${CMAKE_CURRENT_SOURCE_DIR}/fresh_directory.cmake")
  add_test(NAME example.${name} COMMAND ${name} "${out}")
  set_tests_properties(example.${name}.prepare PROPERTIES FIXTURES_SETUP ${name}_dir LABELS example)
  set_tests_properties(example.${name} PROPERTIES
    FIXTURES_REQUIRED ${name}_dir FIXTURES_SETUP ${name}_output LABELS example)
  if(Python3_Interpreter_FOUND)
    add_test(NAME example.${name}.output
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_output.py" ${name} "${out}")
    set_tests_properties(example.${name}.output PROPERTIES
      FIXTURES_REQUIRED ${name}_output LABELS example)
  endif()
endfunction()

nldyn_add_example(pendulum_phase_portrait)
nldyn_add_example(cart_pole_free)
nldyn_add_example(cart_pole_lqr)
nldyn_add_example(integrator_comparison)
nldyn_add_example(duffing)
nldyn_add_example(stick_slip)
nldyn_add_example(double_pendulum)
nldyn_add_example(cart_pole_swing_up)
nldyn_add_example(pendulum_ekf)
nldyn_add_example(parameter_identification)
# Thread ensembles: they start threads.
find_package(Threads REQUIRED)
nldyn_add_example(cart_pole_basin)
target_link_libraries(cart_pole_basin PRIVATE Threads::Threads)
nldyn_add_example(duffing_bifurcation)
target_link_libraries(duffing_bifurcation PRIVATE Threads::Threads)

# Ensembles over MPI (include/nldyn/parallel), when MPI is found: each example runs on 2 ranks
# (writing a results file), on 1 rank, and as a plain binary that resumes from the 2-rank run's
# results file (every member restored, none computed). The three runs' CSV files must equal each
# other and the thread example's byte for byte: the same members, whatever the ranks.
if(TARGET nldyn::mpi)
  function(nldyn_add_mpi_example name thread_example)
    # ARGN: pairs (MPI file, thread file) of CSV names to compare, then "--", the MPI files.
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE nldyn::mpi Threads::Threads)
    nldyn_set_warnings(${name})
    set(out "${NLDYN_EXAMPLE_OUTPUT_DIR}/${name}")
    set(runs np2 np1 plain)
    foreach(run IN LISTS runs)
      add_test(NAME example.${name}.${run}.prepare
        COMMAND "${CMAKE_COMMAND}" -DDIR=${out}/${run} -P "${CMAKE_CURRENT_SOURCE_DIR}/fresh_directory.cmake")
      set_tests_properties(example.${name}.${run}.prepare PROPERTIES
        FIXTURES_SETUP ${name}_${run}_dir LABELS "example;mpi")
    endforeach()
    # Two ranks of two threads each, on two cores: oversubscribed, as a cluster node may be.
    nldyn_add_mpi_test(example.${name}.np2 2 $<TARGET_FILE:${name}> ${out}/np2 41 2
                       ${out}/np2/sweep.bin)
    nldyn_add_mpi_test(example.${name}.np1 1 $<TARGET_FILE:${name}> ${out}/np1 41 2)
    nldyn_add_mpi_test(example.${name}.plain 0 $<TARGET_FILE:${name}> ${out}/plain 41 1
                       ${out}/np2/sweep.bin)
    set_tests_properties(example.${name}.np2 PROPERTIES
      FIXTURES_REQUIRED ${name}_np2_dir FIXTURES_SETUP ${name}_np2_output LABELS "example;mpi")
    set_tests_properties(example.${name}.np1 PROPERTIES
      FIXTURES_REQUIRED ${name}_np1_dir FIXTURES_SETUP ${name}_np1_output LABELS "example;mpi")
    set_tests_properties(example.${name}.plain PROPERTIES
      FIXTURES_REQUIRED "${name}_plain_dir;${name}_np2_output"
      FIXTURES_SETUP ${name}_plain_output LABELS "example;mpi")
    set(pairs "")
    cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "THREAD_PAIRS;FILES")
    foreach(file IN LISTS arg_FILES)
      list(APPEND pairs ${out}/np1/${file} ${out}/np2/${file} ${out}/plain/${file} ${out}/np2/${file})
    endforeach()
    set(thread_pairs ${arg_THREAD_PAIRS})
    list(LENGTH thread_pairs count)
    math(EXPR last "${count} - 1")
    foreach(k RANGE 0 ${last} 2)
      math(EXPR j "${k} + 1")
      list(GET thread_pairs ${k} mpi_file)
      list(GET thread_pairs ${j} thread_file)
      list(APPEND pairs ${out}/np2/${mpi_file}
           ${NLDYN_EXAMPLE_OUTPUT_DIR}/${thread_example}/${thread_file})
    endforeach()
    string(REPLACE ";" "|" pairs_arg "${pairs}")
    add_test(NAME example.${name}.same
      COMMAND "${CMAKE_COMMAND}" "-DPAIRS=${pairs_arg}" -P "${CMAKE_CURRENT_SOURCE_DIR}/same_files.cmake")
    set_tests_properties(example.${name}.same PROPERTIES
      FIXTURES_REQUIRED "${name}_np1_output;${name}_np2_output;${name}_plain_output;${thread_example}_output"
      LABELS "example;mpi")
    if(Python3_Interpreter_FOUND)
      add_test(NAME example.${name}.output
        COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_output.py" ${name} "${out}/np2")
      set_tests_properties(example.${name}.output PROPERTIES
        FIXTURES_REQUIRED ${name}_np2_output LABELS "example;mpi")
    endif()
  endfunction()
  nldyn_add_mpi_example(duffing_bifurcation_mpi duffing_bifurcation
    THREAD_PAIRS duffing_bifurcation_mpi.csv duffing_bifurcation.csv
                 duffing_bifurcation_mpi_period.csv duffing_bifurcation_period.csv
    FILES duffing_bifurcation_mpi.csv duffing_bifurcation_mpi_period.csv)
  nldyn_add_mpi_example(cart_pole_basin_mpi cart_pole_basin
    THREAD_PAIRS cart_pole_basin_mpi.csv cart_pole_basin.csv
    FILES cart_pole_basin_mpi.csv cart_pole_basin_mpi_unlimited.csv)
endif()

# `cmake --build <dir> --target figures` runs every example and draws docs/images/*.png. It
# needs a Python with numpy and matplotlib (Debian: python3-matplotlib): the one CMake found,
# else the system's /usr/bin/python3 (a user-installed Python may lack matplotlib).
if(NOT NLDYN_PLOT_PYTHON)
  foreach(candidate IN ITEMS "${Python3_EXECUTABLE}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import matplotlib, numpy"
        RESULT_VARIABLE has_matplotlib OUTPUT_QUIET ERROR_QUIET)
      if(has_matplotlib EQUAL 0)
        set(NLDYN_PLOT_PYTHON "${candidate}" CACHE FILEPATH "Python with matplotlib for figures")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NLDYN_PLOT_PYTHON)
  set(figure_dir "${NLDYN_EXAMPLE_OUTPUT_DIR}/figures")
  # The MPI examples at their figure sizes, as plain binaries (one rank, all cores); for the
  # timed runs of BENCHMARKS.md run them under mpirun.
  set(mpi_figures "")
  set(mpi_examples "")
  if(TARGET nldyn::mpi)
    set(mpi_figures COMMAND duffing_bifurcation_mpi "${figure_dir}" 2000
                    COMMAND cart_pole_basin_mpi "${figure_dir}" 512)
    set(mpi_examples duffing_bifurcation_mpi cart_pole_basin_mpi)
  endif()
  add_custom_target(figures
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${figure_dir}"
    COMMAND pendulum_phase_portrait "${figure_dir}"
    COMMAND cart_pole_free "${figure_dir}"
    COMMAND cart_pole_lqr "${figure_dir}"
    COMMAND integrator_comparison "${figure_dir}"
    COMMAND duffing "${figure_dir}"
    COMMAND stick_slip "${figure_dir}"
    COMMAND double_pendulum "${figure_dir}"
    COMMAND cart_pole_swing_up "${figure_dir}"
    COMMAND pendulum_ekf "${figure_dir}"
    COMMAND parameter_identification "${figure_dir}"
    COMMAND cart_pole_basin "${figure_dir}" 201
    COMMAND duffing_bifurcation "${figure_dir}" 1201
    ${mpi_figures}
    COMMAND "${NLDYN_PLOT_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/plot.py" "${figure_dir}"
            "${PROJECT_SOURCE_DIR}/docs/images"
    DEPENDS pendulum_phase_portrait cart_pole_free cart_pole_lqr integrator_comparison duffing
            stick_slip double_pendulum cart_pole_swing_up pendulum_ekf parameter_identification
            cart_pole_basin duffing_bifurcation ${mpi_examples}
    COMMENT "Running the examples and drawing their figures into docs/images"
    VERBATIM)
endif()
