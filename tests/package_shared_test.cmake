# The installed package with a shared libriembez (ctest -L package):
#   1. configure this source tree in a scratch folder with
#      BUILD_SHARED_LIBS=ON (tests, benchmarks and the Python module off) and
#      build it, the library and the CLI made from the calling build's
#      position-independent objects (RIEMBEZ_PREBUILT_OBJECTS and
#      RIEMBEZ_PREBUILT_CLI_OBJECTS): links, no compile;
#   2. run package_test.cmake on that build with EXPECTED_LIBRARY=shared:
#      install into a scratch prefix; the layout (libriembez.so.0.1.0, its
#      soname link libriembez.so.0.1 and the link libriembez.so; no .a); the
#      installed CLI, which must find the library through its RPATH; the
#      headers; the consumer, which must need libriembez.so.0.1 and run; the
#      refused versions.
#
# Why the objects are reused. Compiling lib/src and the CLI again for a
# shared library takes about 15 CPU-minutes (the Ceres autodiff units), 7.5
# minutes of two idle cores, more than the rest of ctest together; the test
# command must stay well inside CI's 40 minutes, and a second full compile
# would spend that on nothing this test checks. What it leaves out: the compile itself. A BUILD_SHARED_LIBS=ON
# compile differs from the reused objects in two flags only: -fPIC is common
# to both; the shared one adds -Driembez_EXPORTS (no source reads it) and
# lacks -fno-semantic-interposition, the static PIC build's flag, which only
# lets calls between the library's own functions be inlined. Everything the
# package promises a shared build (the CMake configuration with
# BUILD_SHARED_LIBS, the soname, the export set without the private
# dependencies, the RPATHs of the installed CLI, linking and running a
# consumer) is checked.
#
# cmake -DSOURCE_DIR=... -DOBJECTS_FILE=... -DWORK_DIR=... -DCONSUMER_DIR=... -DEXPECTED_VERSION=...
#       [-DCXX_COMPILER=...] [-DCOMPILER_LAUNCHER=...] [-DBUILD_TYPE=...] -P package_shared_test.cmake
#
# OBJECTS_FILE is the calling build's list of objects (an initial-cache
# script that sets the two variables). WORK_DIR is wiped first.
cmake_minimum_required(VERSION 3.20)

foreach(var SOURCE_DIR OBJECTS_FILE WORK_DIR CONSUMER_DIR EXPECTED_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "package_shared_test: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED BUILD_TYPE OR BUILD_TYPE STREQUAL "")
  set(BUILD_TYPE Release)
endif()
if(NOT EXISTS ${OBJECTS_FILE})
  message(FATAL_ERROR "package_shared_test: ${OBJECTS_FILE} is missing (the calling build's configure writes it)")
endif()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(scratch ${WORK_DIR}/build)

set(scratch_args
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
  -DBUILD_SHARED_LIBS=ON
  -DRIEMBEZ_BUILD_TESTS=OFF
  -DRIEMBEZ_BUILD_BENCHMARKS=OFF
  -DRIEMBEZ_PYTHON=OFF
  -C ${OBJECTS_FILE})
if(CXX_COMPILER)
  list(APPEND scratch_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
# Instrumented objects (the sanitizer build's) link only with the sanitizer
# runtimes, which RIEMBEZ_SANITIZE adds to every link.
if(SANITIZE)
  list(APPEND scratch_args -DRIEMBEZ_SANITIZE=ON)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${scratch} ${scratch_args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "package_shared_test: configuring ${SOURCE_DIR} with BUILD_SHARED_LIBS=ON failed (${rc}):\n"
                      "${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${scratch}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "package_shared_test: building the shared library failed (${rc}):\n${out}${err}")
endif()
# Reused objects only: a compile here would mean the list did not reach
# the configuration (and this test would cost a full build).
if(out MATCHES "Building CXX object")
  message(FATAL_ERROR "package_shared_test: the scratch build compiled sources instead of linking the "
                      "prebuilt objects:\n${out}")
endif()

set(BUILD_DIR ${scratch})
set(WORK_DIR ${WORK_DIR}/package)
set(EXPECTED_LIBRARY shared)
include(${CMAKE_CURRENT_LIST_DIR}/package_test.cmake)
