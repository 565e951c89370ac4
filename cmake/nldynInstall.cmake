# SPDX-License-Identifier: MIT
# Install rules: headers, the exported target, the CMake package files and a pkg-config file.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(NLDYN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cmake/nldyn"
    CACHE STRING "Where nldyn's CMake package files are installed")

install(DIRECTORY include/nldyn DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS nldyn EXPORT nldynTargets)
if(TARGET nldyn_batch)
  install(TARGETS nldyn_batch EXPORT nldynTargets)
endif()
if(TARGET nldyn_mpi)
  install(TARGETS nldyn_mpi EXPORT nldynTargets)
endif()
install(EXPORT nldynTargets
  NAMESPACE nldyn::
  DESTINATION "${NLDYN_INSTALL_CMAKEDIR}")

configure_package_config_file(
  cmake/nldynConfig.cmake.in "${PROJECT_BINARY_DIR}/nldynConfig.cmake"
  INSTALL_DESTINATION "${NLDYN_INSTALL_CMAKEDIR}")
# A header-only library has no architecture; the same files serve 32- and 64-bit consumers.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/nldynConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES
  "${PROJECT_BINARY_DIR}/nldynConfig.cmake"
  "${PROJECT_BINARY_DIR}/nldynConfigVersion.cmake"
  DESTINATION "${NLDYN_INSTALL_CMAKEDIR}")

configure_file(cmake/nldyn.pc.in "${PROJECT_BINARY_DIR}/nldyn.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/nldyn.pc" DESTINATION "${CMAKE_INSTALL_DATADIR}/pkgconfig")
