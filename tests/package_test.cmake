# The installed package, end to end (ctest -L package):
#   1. cmake --install the build tree into a scratch prefix;
#   2. check the layout, the installed CLI's --version, and that no installed
#      header includes a private header or one of a PRIVATE dependency;
#   3. configure, build and run tests/package_consumer/ against the prefix
#      (find_package(riembez 0.1), riembez::riembez) and check its output;
#   4. check that find_package refuses the versions this one does not
#      satisfy: 0.0 (older minor: in 0.x a minor step may break, see
#      cmake/install.cmake), 0.2 and 1.0 (newer).
# EXPECTED_LIBRARY (static or shared) is the kind of library the build
# made: the installed files, and what the installed CLI and the consumer
# need at run time (readelf's NEEDED entries), are checked against it.
#
# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DEXPECTED_VERSION=... -DEXPECTED_LIBRARY=static|shared
#       [-DCXX_COMPILER=...] [-DCOMPILER_LAUNCHER=...] [-DBUILD_TYPE=...] -P package_test.cmake
# (tests/package_shared_test.cmake includes this file after making a shared build.)
#
# WORK_DIR is wiped first. It is a fixed folder (in the build tree), so that
# the consumer's compile line is the same on every run and a compiler
# launcher such as ccache can reuse its object.
cmake_minimum_required(VERSION 3.20)

foreach(var BUILD_DIR WORK_DIR CONSUMER_DIR EXPECTED_VERSION EXPECTED_LIBRARY)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "package_test: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED BUILD_TYPE OR BUILD_TYPE STREQUAL "")
  set(BUILD_TYPE Release)
endif()
if(NOT EXPECTED_LIBRARY MATCHES "^(static|shared)$")
  message(FATAL_ERROR "package_test: EXPECTED_LIBRARY must be static or shared, got '${EXPECTED_LIBRARY}'")
endif()
find_program(READELF readelf)
if(NOT READELF)
  message(FATAL_ERROR "package_test: readelf (binutils) not found; it reads what the installed programs need")
endif()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(fail)
  string(JOIN "" text ${ARGN})
  message(FATAL_ERROR "package_test: ${text}")
endfunction()

# --- 1. install --------------------------------------------------------------
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("cmake --install ${BUILD_DIR} --prefix ${prefix} failed (${rc}):\n${out}${err}")
endif()

# --- 2. layout, CLI, headers --------------------------------------------------
file(GLOB config_files ${prefix}/lib*/cmake/riembez/riembezConfig.cmake)
file(GLOB version_files ${prefix}/lib*/cmake/riembez/riembezConfigVersion.cmake)
file(GLOB libraries ${prefix}/lib*/libriembez.a ${prefix}/lib*/libriembez.so*)
foreach(what config_files version_files libraries)
  if(NOT ${what})
    fail("nothing installed for ${what} under ${prefix}")
  endif()
endforeach()
if(NOT EXISTS ${prefix}/bin/riembez)
  fail("the CLI is not installed at ${prefix}/bin/riembez")
endif()

# The library of the kind expected, and nothing of the other kind. A shared
# one is libriembez.so.X.Y.Z with the soname link libriembez.so.X.Y (a 0.x
# minor step may break the ABI, CMakeLists.txt) and the link libriembez.so.
string(REGEX MATCH "^[0-9]+\\.[0-9]+" soversion "${EXPECTED_VERSION}")
set(soname libriembez.so.${soversion})
file(GLOB static_libraries ${prefix}/lib*/libriembez.a)
file(GLOB shared_libraries ${prefix}/lib*/libriembez.so*)
if(EXPECTED_LIBRARY STREQUAL "static")
  if(NOT static_libraries OR shared_libraries)
    fail("expected libriembez.a alone, found: ${static_libraries} ${shared_libraries}")
  endif()
else()
  if(static_libraries)
    fail("a shared build installed a static library too: ${static_libraries}")
  endif()
  foreach(name libriembez.so.${EXPECTED_VERSION} ${soname} libriembez.so)
    file(GLOB found ${prefix}/lib*/${name})
    if(NOT found)
      fail("${name} is not installed (found: ${shared_libraries})")
    endif()
  endforeach()
  file(GLOB real ${prefix}/lib*/libriembez.so.${EXPECTED_VERSION})
  execute_process(COMMAND ${READELF} -d ${real} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT dynamic MATCHES "\\(SONAME\\)[^\n]*\\[${soname}\\]")
    fail("${real} does not have the soname ${soname}:\n${dynamic}")
  endif()
endif()

# What a program needs at run time: with a shared library, libriembez's
# soname (found through the program's RPATH or RUNPATH); with a static one,
# no libriembez at all.
function(check_needed program)
  execute_process(COMMAND ${READELF} -d ${program} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    fail("readelf -d ${program} failed")
  endif()
  string(FIND "${dynamic}" "[${soname}]" at)
  if(EXPECTED_LIBRARY STREQUAL "shared" AND at EQUAL -1)
    fail("${program} does not need ${soname}, with a shared riembez:\n${dynamic}")
  endif()
  if(EXPECTED_LIBRARY STREQUAL "static" AND dynamic MATCHES "libriembez")
    fail("${program} needs a shared libriembez, with a static riembez:\n${dynamic}")
  endif()
endfunction()
check_needed(${prefix}/bin/riembez)
execute_process(COMMAND ${prefix}/bin/riembez --version
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0 OR NOT out STREQUAL "riembez ${EXPECTED_VERSION}")
  fail("installed riembez --version: exit ${rc}, printed '${out}${err}', expected 'riembez ${EXPECTED_VERSION}'")
endif()

# An installed header may include the standard library (<vector>: no
# slash), Eigen (PUBLIC) and installed riembez headers, nothing else: not
# lib/src, and not the PRIVATE dependencies, whose include paths a consumer
# does not get. The two headers below exist for programs that use Ceres
# themselves (they find and link Ceres on their own); no other installed
# header may include them, so the rest of the API stays free of Ceres.
set(ceres_headers riembez/geometry/jet_support.hpp riembez/methods/ceres_methods.hpp)
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/*)
if(NOT "riembez/methods/method.hpp" IN_LIST headers)
  fail("the public headers are not installed in ${prefix}/include (found: ${headers})")
endif()
set(problems "")
foreach(header ${headers})
  file(STRINGS ${prefix}/include/${header} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
      set(inc ${CMAKE_MATCH_1})
      if(inc MATCHES "^(Eigen|unsupported/Eigen)/" OR NOT inc MATCHES "/")
        continue()
      endif()
      if(inc MATCHES "^ceres/" AND header IN_LIST ceres_headers)
        continue()
      endif()
      if(inc MATCHES "^riembez/" AND EXISTS ${prefix}/include/${inc})
        continue()
      endif()
    elseif(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
      set(inc ${CMAKE_MATCH_1})
      if(inc MATCHES "^riembez/" AND EXISTS ${prefix}/include/${inc})
        if(NOT inc IN_LIST ceres_headers OR header IN_LIST ceres_headers)
          continue()
        endif()
      endif()
    else()
      set(inc "?")
    endif()
    string(APPEND problems "\n  ${header}: ${line}")
  endforeach()
endforeach()
if(problems)
  fail("installed headers include what a consumer of riembez::riembez does not have:${problems}")
endif()

# --- 3. the consumer ----------------------------------------------------------
set(configure_args
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
  -DCMAKE_PREFIX_PATH=${prefix}
  # Only the scratch prefix may provide riembez: not a package registry.
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(COMPILER_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()

set(consumer ${WORK_DIR}/consumer)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer} ${configure_args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("configuring the consumer failed (${rc}):\n${out}${err}")
endif()
string(FIND "${out}" "riembez ${EXPECTED_VERSION} from ${prefix}/" at)
if(at EQUAL -1)
  fail("the consumer did not find riembez ${EXPECTED_VERSION} in ${prefix}:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("building the consumer failed (${rc}):\n${out}${err}")
endif()
check_needed(${consumer}/consumer)
execute_process(COMMAND ${consumer}/consumer
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "consumer output:\n${out}${err}")
if(NOT rc EQUAL 0)
  fail("the consumer exited ${rc}:\n${out}${err}")
endif()

# Exact lines, then numbers below bounds (tests/package_consumer/main.cpp
# says why each answer is known). Measured: deviations of order 1e-16,
# interpolation error 1e-16, C2 defect 1e-14.
foreach(expected
    "methods: 12"
    "geodesic angle at t=1.5: 0.450000000000"
    "geodesic axis z: 1.000000000000"
    "walk status: ok")
  string(FIND "${out}" "${expected}\n" at)
  if(at EQUAL -1)
    fail("the consumer's output lacks the line '${expected}'")
  endif()
endforeach()
foreach(bound "geodesic deviation:1e-13" "walk interp_err_max:1e-12" "walk c2_defect_max:1e-9")
  string(REPLACE ":" ";" bound "${bound}")
  list(GET bound 0 name)
  list(GET bound 1 limit)
  if(NOT out MATCHES "${name}: ([^\n]+)\n")
    fail("the consumer's output lacks '${name}'")
  endif()
  set(value ${CMAKE_MATCH_1})
  # LESS is false for a value that is not a number ("nan"), so that fails too.
  if(NOT value LESS limit)
    fail("${name} is ${value}, not below ${limit}")
  endif()
endforeach()

# --- 4. incompatible versions are refused --------------------------------------
foreach(requested 0.0 0.2 1.0)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/refuse-${requested}
      ${configure_args} -DRIEMBEZ_REQUESTED_VERSION=${requested}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    fail("find_package(riembez ${requested}) accepted riembez ${EXPECTED_VERSION}")
  endif()
  if(NOT err MATCHES "compatible with requested version \"${requested}\"")
    fail("find_package(riembez ${requested}) failed, but not for its version:\n${out}${err}")
  endif()
endforeach()

message(STATUS "package_test: riembez ${EXPECTED_VERSION} (${EXPECTED_LIBRARY} library) installs, is found, links "
               "and runs; 0.0, 0.2 and 1.0 are refused")
