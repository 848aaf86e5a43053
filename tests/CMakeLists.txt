find_package(GTest REQUIRED)
find_package(Ceres REQUIRED)
find_package(Python3 COMPONENTS Interpreter)
include(GoogleTest)

# Each tests/test_*.cpp is its own executable, discovered by ctest.
file(GLOB RIEMBEZ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RIEMBEZ_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE riembez::riembez GTest::gtest GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
  target_compile_options(${name} PRIVATE ${RIEMBEZ_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    RIEMBEZ_CLI="$<TARGET_FILE:riembez_cli>"
    RIEMBEZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RIEMBEZ_PYTHON="${Python3_EXECUTABLE}")
  if(name MATCHES "jet|ceres|cubic")
    # Tests that use Ceres headers themselves (Jets, manifold checks).
    target_link_libraries(${name} PRIVATE Ceres::ceres)
  endif()
  add_dependencies(${name} riembez_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# test_so_n_jets tests a class internal to the library (lib/src/curves/bezier_so_n.hpp).
target_include_directories(test_so_n_jets PRIVATE ${CMAKE_SOURCE_DIR}/lib/src)

# The Python scripts (plot.py, render_fig1.py, make_report.py) on a small
# results folder made by the real binary: Debian's python3 (matplotlib).
add_test(NAME scripts.SmokeOnASmallResultsFolder
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_scripts.py $<TARGET_FILE:riembez_cli> ${CMAKE_SOURCE_DIR})

# riembez against the independent Python reference of scripts/reference/
# (sa-c1 and the exact C2 curve on S^2 and SPD(3)).
add_test(NAME reference.SaC1AndExactC2OnSphereAndSpdAgreeWithIndependentPython
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_reference_symspace.py $<TARGET_FILE:riembez_cli> ${CMAKE_SOURCE_DIR})

# scripts/compare_results.py (the check that merged shards equal the
# unsharded run, timings aside) on edited copies of results/sweep-N.
# Natural, clamped and periodic ends on R^m against scipy's CubicSpline
# (skips with 77 without scipy; test.sh sets RIEMBEZ_REQUIRE_SCIPY=1).
add_test(NAME ends.NaturalClampedPeriodicEqualScipyCubicSpline
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_ends_scipy.py $<TARGET_FILE:riembez_cli>)
set_tests_properties(ends.NaturalClampedPeriodicEqualScipyCubicSpline PROPERTIES SKIP_RETURN_CODE 77)

# docs/guide.md's commands, run as written from a scratch folder laid out as
# a checkout (its Python block needs the module).
if(RIEMBEZ_PYTHON)
  add_test(NAME docs.GuideCommandsRunAsWritten
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_guide.py ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(docs.GuideCommandsRunAsWritten PROPERTIES LABELS docs TIMEOUT 300)
  if(RIEMBEZ_PYTHON_SANITIZER_ENV)
    set_tests_properties(docs.GuideCommandsRunAsWritten PROPERTIES ENVIRONMENT "${RIEMBEZ_PYTHON_SANITIZER_ENV}"
      ENVIRONMENT_MODIFICATION "${RIEMBEZ_PYTHON_SANITIZER_ENV_MOD}")
  endif()
endif()

add_test(NAME scripts.CompareResultsIgnoresOnlyTimings
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_results.py ${CMAKE_SOURCE_DIR})

# The installed package: cmake --install into a scratch prefix, then a
# separate project (tests/package_consumer/) finds, links and runs it, and
# find_package refuses incompatible versions (tests/package_test.cmake). The
# consumer is built with this build's compiler and launcher (ccache reuses
# its object when nothing changed).
add_test(NAME package.InstallFindPackageLinkAndRun
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
    -DEXPECTED_VERSION=${PROJECT_VERSION}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DEXPECTED_LIBRARY=$<IF:$<STREQUAL:$<TARGET_PROPERTY:riembez,TYPE>,SHARED_LIBRARY>,shared,static>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
set_tests_properties(package.InstallFindPackageLinkAndRun PROPERTIES LABELS package TIMEOUT 300)

# The same for a shared libriembez, from a scratch configuration of this
# source tree with BUILD_SHARED_LIBS=ON (tests/package_shared_test.cmake).
# Its library and CLI are linked from this build's objects, which are
# position-independent when the static library serves the Python module,
# rather than compiled a second time (about 15 CPU-minutes); see that file
# for what this leaves out. Other builds (a shared one, whose own
# package test covers it, or a static one without PIC) do not register it.
get_target_property(RIEMBEZ_PIC riembez POSITION_INDEPENDENT_CODE)
get_target_property(RIEMBEZ_TYPE riembez TYPE)
if(RIEMBEZ_TYPE STREQUAL "STATIC_LIBRARY" AND RIEMBEZ_PIC)
  set(RIEMBEZ_OBJECTS_FILE ${CMAKE_CURRENT_BINARY_DIR}/package_shared_objects.cmake)
  file(GENERATE OUTPUT ${RIEMBEZ_OBJECTS_FILE} CONTENT
"set(RIEMBEZ_PREBUILT_OBJECTS \"$<TARGET_OBJECTS:riembez>\" CACHE STRING \"\")
set(RIEMBEZ_PREBUILT_CLI_OBJECTS \"$<TARGET_OBJECTS:riembez_cli>\" CACHE STRING \"\")
")
  add_test(NAME package.SharedLibraryInstallFindPackageLinkAndRun
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
      -DOBJECTS_FILE=${RIEMBEZ_OBJECTS_FILE}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_shared_test
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_consumer
      -DEXPECTED_VERSION=${PROJECT_VERSION}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      "-DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DSANITIZE=${RIEMBEZ_SANITIZE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package_shared_test.cmake)
  set_tests_properties(package.SharedLibraryInstallFindPackageLinkAndRun PROPERTIES LABELS package TIMEOUT 600)
else()
  message(STATUS "riembez: package.SharedLibraryInstallFindPackageLinkAndRun needs a static position-independent "
                 "library (RIEMBEZ_PYTHON ON); not registered")
endif()

# Sharded sweeps on a real one-node Slurm (scripts/test-slurm.sh): an 8-task
# array of configs/sweep-N.yaml, one task cancelled and requeued, merged and
# compared with the unsharded run. About 70 s on 2 cores, both of them busy
# (PROCESSORS 2). The script exits 77, a skip, when not run as root or when
# slurm-wlm and munge cannot be installed.
add_test(NAME slurm.ShardedSweepWithARequeuedTaskMergesToTheUnshardedTable
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/test-slurm.sh ${CMAKE_BINARY_DIR})
set_tests_properties(slurm.ShardedSweepWithARequeuedTaskMergesToTheUnshardedTable PROPERTIES
  LABELS slurm SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 1200)
