# `cmake --install` lays out an installable package:
#   bin/riembez                              the command-line program
#   include/riembez/...                      the public headers (lib/include)
#   lib/libriembez.a or .so                  the library
#   lib/cmake/riembez/riembezConfig.cmake    for find_package(riembez 0.1)
#   lib/cmake/riembez/riembezConfigVersion.cmake, riembezTargets*.cmake
# so that another project can write
#   find_package(riembez 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE riembez::riembez)
# tests/package_consumer/ is such a project; ctest -L package installs this
# build into a scratch prefix and builds, runs and checks it.
include(CMakePackageConfigHelpers)

set(RIEMBEZ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/riembez)

install(TARGETS riembez EXPORT riembezTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS riembez_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/lib/include/riembez
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT riembezTargets
  NAMESPACE riembez::
  FILE riembezTargets.cmake
  DESTINATION ${RIEMBEZ_INSTALL_CMAKEDIR})

# The config looks up the dependencies the installed target's link interface
# names: Eigen always (PUBLIC: the headers use it); for a static library also
# the PRIVATE ones whose code the consumer's link must pull in (yaml-cpp,
# Threads, Ceres, NLopt). A shared library carries those itself.
get_target_property(RIEMBEZ_LIBRARY_TYPE riembez TYPE)
if(RIEMBEZ_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(RIEMBEZ_STATIC_LIBRARY ON)
else()
  set(RIEMBEZ_STATIC_LIBRARY OFF)
endif()
configure_package_config_file(
  ${CMAKE_SOURCE_DIR}/cmake/riembezConfig.cmake.in
  ${CMAKE_BINARY_DIR}/riembezConfig.cmake
  INSTALL_DESTINATION ${RIEMBEZ_INSTALL_CMAKEDIR})

# Compatibility: riembez is 0.x, and in 0.x the minor number is the one that
# announces breaking changes (Semantic Versioning makes no promise below
# 1.0; the usual reading, Cargo's too, is 0.MINOR as the major). So a
# request for 0.1 accepts 0.1.z with z >= the requested patch, and refuses
# 0.2 and 1.0: SameMajorVersion would let 0.2 satisfy a request for 0.1.
# From 1.0 on, SameMajorVersion is the rule to switch to.
write_basic_package_version_file(
  ${CMAKE_BINARY_DIR}/riembezConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)

install(FILES
  ${CMAKE_BINARY_DIR}/riembezConfig.cmake
  ${CMAKE_BINARY_DIR}/riembezConfigVersion.cmake
  DESTINATION ${RIEMBEZ_INSTALL_CMAKEDIR})
