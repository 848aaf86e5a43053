# The Python package `riembez` (`import riembez`): the compiled extension
# riembez._riembez (pybind11, one translation unit, no Ceres headers) and the
# pure-Python layer riembez/__init__.py that shapes the API around it.
#
# Build tree: build/python/riembez/ holds both, so PYTHONPATH=build/python
# imports it. `cmake --install` puts the package into the interpreter's
# platlib under CMAKE_INSTALL_PREFIX (RIEMBEZ_PYTHON_INSTALL_DIR).

set(RIEMBEZ_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python)

# In the sanitizer build, without pybind11's extras (link-time optimisation
# and stripping): LTO there only lengthens the link, and a stripped module
# has no names in the sanitizers' stacks.
if(RIEMBEZ_SANITIZE)
  pybind11_add_module(_riembez MODULE NO_EXTRAS riembez_module.cpp)
else()
  pybind11_add_module(_riembez MODULE riembez_module.cpp)
endif()
target_link_libraries(_riembez PRIVATE riembez::riembez)
target_compile_options(_riembez PRIVATE ${RIEMBEZ_WARNINGS})
target_compile_definitions(_riembez PRIVATE RIEMBEZ_VERSION="${PROJECT_VERSION}")
# The static library's symbols stay inside the module: another extension
# that links its own riembez (or Eigen-using code with the same inline
# symbols) cannot bind to ours.
target_link_options(_riembez PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(_riembez PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RIEMBEZ_PYTHON_BUILD_DIR}/riembez)

# The pure-Python files, copied beside the extension (configure_file reruns
# when a source changes, so the build tree never holds a stale copy).
set(RIEMBEZ_PYTHON_FILES __init__.py)
foreach(f ${RIEMBEZ_PYTHON_FILES})
  configure_file(riembez/${f} ${RIEMBEZ_PYTHON_BUILD_DIR}/riembez/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to CMAKE_INSTALL_PREFIX:
# the platlib path of the interpreter's default install scheme. Debian's
# python3 installs local packages with its posix_local scheme, whose paths
# are {base}/local/lib/python3.X/dist-packages for base /usr, i.e. the
# prefix /usr/local already contains the "local": so on Debian the default
# is lib/python3.X/dist-packages, which the default prefix /usr/local puts
# on python3's sys.path. Elsewhere it is lib/python3.X/site-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sysconfig
scheme = sysconfig.get_default_scheme() if hasattr(sysconfig, "get_default_scheme") else sysconfig._get_default_scheme()
root = "/PREFIX"
path = sysconfig.get_path("platlib", scheme, vars={"base": root, "platbase": root})
rel = os.path.relpath(path, root)
if scheme == "posix_local" and rel.startswith("local" + os.sep):
    rel = rel[len("local" + os.sep):]
print(rel, end="")
]=]
  OUTPUT_VARIABLE RIEMBEZ_PYTHON_PLATLIB
  RESULT_VARIABLE RIEMBEZ_PYTHON_PLATLIB_RC)
if(NOT RIEMBEZ_PYTHON_PLATLIB_RC EQUAL 0 OR RIEMBEZ_PYTHON_PLATLIB STREQUAL "")
  set(RIEMBEZ_PYTHON_PLATLIB lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(RIEMBEZ_PYTHON_INSTALL_DIR ${RIEMBEZ_PYTHON_PLATLIB} CACHE STRING
  "Where cmake --install puts the Python package riembez/, relative to CMAKE_INSTALL_PREFIX")
message(STATUS "riembez: Python module for ${Python3_EXECUTABLE}; installs into <prefix>/${RIEMBEZ_PYTHON_INSTALL_DIR}")
# With a shared libriembez the extension finds it in the prefix's libdir.
file(RELATIVE_PATH RIEMBEZ_PY_TO_LIB /${RIEMBEZ_PYTHON_INSTALL_DIR}/riembez /${CMAKE_INSTALL_LIBDIR})
set_target_properties(_riembez PROPERTIES INSTALL_RPATH "$ORIGIN/${RIEMBEZ_PY_TO_LIB}")
install(TARGETS _riembez LIBRARY DESTINATION ${RIEMBEZ_PYTHON_INSTALL_DIR}/riembez COMPONENT python)
foreach(f ${RIEMBEZ_PYTHON_FILES})
  install(FILES riembez/${f} DESTINATION ${RIEMBEZ_PYTHON_INSTALL_DIR}/riembez COMPONENT python)
endforeach()

if(RIEMBEZ_BUILD_TESTS)
  # unittest suites (no pytest needed), each its own ctest, run by the
  # interpreter the module was built for, against the build tree's package
  # and the CLI of this build (they compare the two).
  set(RIEMBEZ_PYTHON_TEST_ENV
    "PYTHONPATH=${RIEMBEZ_PYTHON_BUILD_DIR}"
    "RIEMBEZ_CLI=$<TARGET_FILE:riembez_cli>"
    "RIEMBEZ_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1")
  # The sanitizer build's preload (RIEMBEZ_PYTHON_SANITIZER_ENV): top-level
  # CMakeLists.txt says why.
  list(APPEND RIEMBEZ_PYTHON_TEST_ENV ${RIEMBEZ_PYTHON_SANITIZER_ENV})
  file(GLOB RIEMBEZ_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${RIEMBEZ_PYTHON_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${RIEMBEZ_PYTHON_TEST_ENV}" LABELS python
      TIMEOUT 300)
    if(RIEMBEZ_PYTHON_SANITIZER_ENV_MOD)
      set_tests_properties(python.${name} PROPERTIES ENVIRONMENT_MODIFICATION "${RIEMBEZ_PYTHON_SANITIZER_ENV_MOD}")
    endif()
  endforeach()
  # `cmake --install` of the package into a scratch prefix, imported from there.
  add_test(NAME python.InstallIntoAPrefixAndImport
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
      -DINSTALL_DIR=${RIEMBEZ_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake)
  set_tests_properties(python.InstallIntoAPrefixAndImport PROPERTIES LABELS "python;package" TIMEOUT 120)
  if(RIEMBEZ_PYTHON_SANITIZER_ENV)
    set_tests_properties(python.InstallIntoAPrefixAndImport PROPERTIES ENVIRONMENT "${RIEMBEZ_PYTHON_SANITIZER_ENV}"
      ENVIRONMENT_MODIFICATION "${RIEMBEZ_PYTHON_SANITIZER_ENV_MOD}")
  endif()
  # The example, as a user runs it: its plot goes to a scratch folder.
  add_test(NAME python.ExampleQuickstartRuns
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/quickstart.py
      ${CMAKE_CURRENT_BINARY_DIR}/example/quickstart.png)
  set_tests_properties(python.ExampleQuickstartRuns PROPERTIES ENVIRONMENT "${RIEMBEZ_PYTHON_TEST_ENV}"
    LABELS python TIMEOUT 300)
  if(RIEMBEZ_PYTHON_SANITIZER_ENV_MOD)
    set_tests_properties(python.ExampleQuickstartRuns PROPERTIES
      ENVIRONMENT_MODIFICATION "${RIEMBEZ_PYTHON_SANITIZER_ENV_MOD}")
  endif()
endif()
