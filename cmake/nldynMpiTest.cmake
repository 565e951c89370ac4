# SPDX-License-Identifier: MIT
# nldyn_add_mpi_test(<name> <ranks> <command> [<arg>...]): a ctest test running <command> on
# <ranks> MPI ranks through mpiexec, or for <ranks> 0 as a plain binary (MPI's singleton init).
# The environment lets Open MPI run as root (CI runs as root) and on more ranks than cores
# (--oversubscribe); other MPI implementations ignore these variables. The test takes
# <ranks> of ctest's job slots, so that `ctest -j2` does not run it beside another.
function(nldyn_add_mpi_test name ranks)
  if(ranks EQUAL 0)
    add_test(NAME ${name} COMMAND ${ARGN})
    set(slots 1)
  else()
    add_test(NAME ${name}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS} ${ARGN}
              ${MPIEXEC_POSTFLAGS})
    set(slots ${ranks})
  endif()
  set_tests_properties(${name} PROPERTIES
    PROCESSORS ${slots}
    TIMEOUT 120
    ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endfunction()
