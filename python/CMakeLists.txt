# SPDX-License-Identifier: MIT
# The nldyn Python module (pybind11 + numpy): built when pybind11 and an interpreter with
# numpy are found, importable from <build>/python, installed into the interpreter's
# site-packages (NLDYN_PYTHON_INSTALL_DIR) by `cmake --install`.

# The interpreter: Python3_EXECUTABLE when given; otherwise the first of `python3` on PATH
# and /usr/bin/python3 (Debian's, which python3-pybind11 and python3-numpy serve) that can
# import pybind11 and numpy. A pyenv or virtualenv python3 first on PATH often lacks them.
if(NOT Python3_EXECUTABLE)
  find_program(nldyn_path_python3 NAMES python3)
  foreach(candidate IN ITEMS "${nldyn_path_python3}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import pybind11, numpy"
        RESULT_VARIABLE nldyn_python_ok OUTPUT_QUIET ERROR_QUIET)
      if(nldyn_python_ok EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python interpreter for nldyn's module")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT Python3_EXECUTABLE)
  message(STATUS "nldyn: Python module not built (no python3 that imports pybind11 and numpy; "
                 "apt-get install python3-pybind11 python3-numpy)")
  return()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pybind11; print(pybind11.get_cmake_dir())"
    OUTPUT_VARIABLE nldyn_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET HINTS "${nldyn_pybind11_dir}")
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "nldyn: Python module not built (Python3 development files or pybind11 not "
                 "found; apt-get install pybind11-dev python3-dev)")
  return()
endif()
message(STATUS "nldyn: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "pybind11 ${pybind11_VERSION})")

# One translation unit per part, so that a 2-core build compiles them side by side: the
# integration entry points per state dimension are the heavy ones.
pybind11_add_module(nldyn_python MODULE NO_EXTRAS
  src/module.cpp
  src/models.cpp
  src/switched.cpp
  src/integrate_2.cpp
  src/integrate_4.cpp
  src/integrate_dynamic.cpp
  src/discrete.cpp
  src/discrete_2.cpp
  src/discrete_4.cpp
  src/discrete_models.cpp
  src/sensitivities_2.cpp
  src/sensitivities_4.cpp
  src/sensitivities_rosenbrock.cpp
  src/sensitivities_rosenbrock_mass_spring.cpp)
target_link_libraries(nldyn_python PRIVATE nldyn::nldyn)
# The vectorised environments step on the batch layer, which needs xsimd.
if(TARGET nldyn_batch)
  target_sources(nldyn_python PRIVATE src/environments.cpp src/batch_systems.cpp
                 src/batch_mass_spring.cpp)
  target_link_libraries(nldyn_python PRIVATE nldyn::batch)
  target_compile_definitions(nldyn_python PRIVATE NLDYN_PYTHON_ENVIRONMENTS=1)
else()
  message(STATUS "nldyn: the Python module's vectorised environments need xsimd (libxsimd-dev)")
endif()
nldyn_set_warnings(nldyn_python)
set_target_properties(nldyn_python PROPERTIES
  OUTPUT_NAME _nldyn
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/nldyn")

# The package next to the extension, so that PYTHONPATH=<build>/python imports it.
set(nldyn_python_package_files __init__.py _nldyn.pyi py.typed vector_env.py)
foreach(file IN LISTS nldyn_python_package_files)
  configure_file(nldyn/${file} "${CMAKE_CURRENT_BINARY_DIR}/nldyn/${file}" COPYONLY)
endforeach()

# `cmake --install <build> --component python` installs the package into the interpreter's
# site-packages, an absolute path that --prefix does not move; so the component is left out
# of a plain `cmake --install` (which installs the C++ package under the prefix only).
if(NLDYN_INSTALL)
  set(NLDYN_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH
    "Where `cmake --install --component python` puts the nldyn package (default: site-packages)")
  install(TARGETS nldyn_python LIBRARY DESTINATION "${NLDYN_PYTHON_INSTALL_DIR}/nldyn"
    COMPONENT python EXCLUDE_FROM_ALL)
  list(TRANSFORM nldyn_python_package_files PREPEND nldyn/)
  install(FILES ${nldyn_python_package_files} DESTINATION "${NLDYN_PYTHON_INSTALL_DIR}/nldyn"
    COMPONENT python EXCLUDE_FROM_ALL)
endif()

if(NLDYN_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, scipy"
    RESULT_VARIABLE nldyn_pytest_ok OUTPUT_QUIET ERROR_QUIET)
  if(nldyn_pytest_ok EQUAL 0)
    add_test(NAME python_tests
      COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
              "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(python_tests PROPERTIES
      LABELS "unit;python"
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
    # README's Python example draws a figure: registered where matplotlib is installed.
    execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import matplotlib"
      RESULT_VARIABLE nldyn_matplotlib_ok OUTPUT_QUIET ERROR_QUIET)
    if(nldyn_matplotlib_ok EQUAL 0)
      add_test(NAME python_readme_example
        COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tests/readme_example.py")
      set_tests_properties(python_readme_example PROPERTIES
        LABELS "unit;python"
        ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
    else()
      message(STATUS "nldyn: README's Python example not registered (needs python3-matplotlib)")
    endif()
  else()
    message(STATUS "nldyn: Python tests not registered (needs pytest and scipy: apt-get install "
                   "python3-pytest python3-scipy)")
  endif()
endif()

execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import scipy"
  RESULT_VARIABLE nldyn_scipy_ok OUTPUT_QUIET ERROR_QUIET)
# The peer benchmark's smoke run goes with the tests (the module is built there anyway), so that
# the bench preset need not build the module a second time.
if((NLDYN_BUILD_TESTS OR NLDYN_BUILD_BENCHMARKS) AND nldyn_scipy_ok EQUAL 0)
  add_test(NAME python_peer_benchmark_smoke
    COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/benchmarks/python/peer_benchmark.py"
            --smoke)
  set_tests_properties(python_peer_benchmark_smoke PROPERTIES
    LABELS benchmark
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  # SciPy's side of the stiff test set (no nldyn module needed), two tolerances.
  add_test(NAME python_stiff_test_set_scipy_smoke
    COMMAND "${Python3_EXECUTABLE}"
            "${PROJECT_SOURCE_DIR}/benchmarks/python/stiff_test_set_scipy.py" --quick)
  set_tests_properties(python_stiff_test_set_scipy_smoke PROPERTIES
    LABELS benchmark ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()
