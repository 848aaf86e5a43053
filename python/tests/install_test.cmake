# ctest python.InstallIntoAPrefixAndImport: `cmake --install` of the python
# component into a scratch prefix, then the installed package imported (and
# used) from there, and the default destination checked against the
# interpreter's own path: with the default prefix /usr/local, Debian's
# python3 imports the package without PYTHONPATH.
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DINSTALL_DIR=<relative> -DPYTHON=... -P install_test.cmake
foreach(v BUILD_DIR WORK_DIR INSTALL_DIR PYTHON)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_test.cmake: -D${v}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component python
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${out}${err}")
endif()
set(site ${prefix}/${INSTALL_DIR})
file(GLOB extension ${site}/riembez/_riembez*.so)
if(NOT EXISTS ${site}/riembez/__init__.py OR NOT extension)
  message(FATAL_ERROR "the package is not where it should be: ${site}/riembez/ holds no __init__.py or _riembez*.so")
endif()
# Only the package: the python component installs nothing else.
file(GLOB_RECURSE installed RELATIVE ${prefix} ${prefix}/*)
list(LENGTH installed count)
if(NOT count EQUAL 2)
  message(FATAL_ERROR "the python component installed ${count} files, expected 2: ${installed}")
endif()

set(check [=[
import os, sys, sysconfig
import numpy as np
import riembez
site, rel = sys.argv[1], sys.argv[2]
assert os.path.realpath(riembez.__file__).startswith(os.path.realpath(site)), riembez.__file__
curve = riembez.interpolate(np.array([np.eye(3)] * 4), method="sa-c1")
assert np.allclose(curve(np.linspace(0, 3, 7)), np.eye(3))
scheme = sysconfig.get_default_scheme() if hasattr(sysconfig, "get_default_scheme") else None
if scheme == "posix_local":
    # Debian: what the default prefix /usr/local gets is on python3's own path.
    default = os.path.join("/usr/local", rel)
    assert default in sys.path, (default, sys.path)
    print("default destination on sys.path:", default)
print("imported", riembez.__version__, "from", os.path.dirname(riembez.__file__))
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
    ${PYTHON} -c "${check}" ${site} ${INSTALL_DIR}
  WORKING_DIRECTORY ${WORK_DIR}  # not the build tree, whose python/riembez would be imported instead
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package did not import and run (${rc}): ${out}${err}")
endif()
