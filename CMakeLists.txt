cmake_minimum_required(VERSION 3.20)
project(riembez VERSION 0.1.0 LANGUAGES CXX)

# riembez: smooth interpolation on Riemannian symmetric spaces (SO(n) first).
# Every dependency comes from find_package; nothing is downloaded at build time.

option(RIEMBEZ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIEMBEZ_BUILD_BENCHMARKS "Build Google Benchmark binaries" OFF)
option(RIEMBEZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIEMBEZ_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; implies the sanitizers)" OFF)

# The Python bindings (python/, `import riembez`): on by default when
# pybind11 (Debian's pybind11-dev) and the interpreter's headers are found.
# Python is looked up first so that pybind11 uses this interpreter
# (-DPython3_EXECUTABLE=/usr/bin/python3, as scripts/build.sh passes).
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_Development.Module_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND RIEMBEZ_FUZZ)
  # The fuzz build (clang, libFuzzer) has no use for the module.
  set(RIEMBEZ_PYTHON_DEFAULT OFF)
  message(STATUS "riembez: RIEMBEZ_PYTHON defaults to OFF in a fuzz build")
elseif(pybind11_FOUND)
  # Also in the sanitizer build: its Python tests preload the ASan runtime
  # into the plain python3 (RIEMBEZ_PYTHON_SANITIZER_ENV below), so the bindings are
  # checked too.
  set(RIEMBEZ_PYTHON_DEFAULT ON)
else()
  set(RIEMBEZ_PYTHON_DEFAULT OFF)
  message(STATUS "riembez: pybind11 or the Python headers not found: RIEMBEZ_PYTHON defaults to OFF "
                 "(scripts/setup.sh installs pybind11-dev, python3-pybind11 and python3-dev)")
endif()
option(RIEMBEZ_PYTHON "Build the Python module (python/, needs pybind11)" ${RIEMBEZ_PYTHON_DEFAULT})
if(RIEMBEZ_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "RIEMBEZ_PYTHON is ON but pybind11 (CONFIG) or the Python headers were not found")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Release by default: Ceres autodiff in Debug is ~60x slower to run.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Ceres (with SuiteSparse: SPARSE_NORMAL_CHOLESKY) for msa-ceres and
# riemannian-cubic; NLopt's full C++ build (the plain find gives a library
# without the C++ algorithms) for sa-c2-shoot.
find_package(Ceres REQUIRED)
find_package(NLopt CONFIG REQUIRED HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)

set(RIEMBEZ_WARNINGS -Wall -Wextra -Wpedantic)
if(RIEMBEZ_FUZZ)
  # ASan + UBSan for the fuzzers: -O1 -g after the build type's -O3 (later
  # flags win), so that the harnesses run fast and stacks are readable.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
elseif(RIEMBEZ_SANITIZE)
  # ASan + UBSan for the test suite (scripts/test.sh's second pass). Every
  # UBSan finding aborts (-fno-sanitize-recover), so a test with undefined
  # behaviour fails instead of printing and passing. The other flags make
  # the build cheap enough to run on every CI job without dropping any
  # check; measured per translation unit (user+sys CPU, g++ 12: the largest,
  # msa_ceres.cpp, 595 s with the former -O1 -g, 358 s -O1 -g1, 258 s
  # -Og -g1, 224 s with all three below; Release -O3 170 s):
  #  -Og   (after the build type's -O3: later flags win) optimises less
  #        than -O1; the tests' run time is in the README;
  #  -g1   line tables only: file:line in every stack, without the variable
  #        and type information that made the objects about 4x larger (800 MB
  #        per test binary) and took 25-40% of the compile time;
  #  ASan checks as calls to the runtime instead of inline code (the same
  #        checks; the huge autodiff functions compile faster).
  set(RIEMBEZ_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -Og -g1)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND RIEMBEZ_SANITIZE_FLAGS --param=asan-instrumentation-with-call-threshold=0)
  elseif(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND RIEMBEZ_SANITIZE_FLAGS -mllvm -asan-instrumentation-with-call-threshold=0)
  endif()
  add_compile_options(${RIEMBEZ_SANITIZE_FLAGS})
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(RIEMBEZ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RIEMBEZ_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage feedback for the fuzzer in every translation unit; the
  # harnesses alone link libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The library: every .cpp under lib/src is part of it (one file per method or
# manifold, so adding one needs no CMake edit).
# Static unless BUILD_SHARED_LIBS is ON; the installed package handles both
# (cmake/riembezConfig.cmake.in).
file(GLOB_RECURSE RIEMBEZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/src/*.cpp)
# For the shared-library package test only (tests/package_shared_test.cmake):
# the library and the CLI made from another build's position-independent
# objects instead of compiling lib/src and experiments/ again, so that the
# shared configuration is configured, linked, installed and used by a
# consumer at the cost of a link. Empty: compile the sources (always, but in
# that test).
set(RIEMBEZ_PREBUILT_OBJECTS "" CACHE STRING "Object files to make the library from instead of lib/src (a test's)")
set(RIEMBEZ_PREBUILT_CLI_OBJECTS "" CACHE STRING "Object files to make the CLI from instead of experiments/ (a test's)")
mark_as_advanced(RIEMBEZ_PREBUILT_OBJECTS RIEMBEZ_PREBUILT_CLI_OBJECTS)
if(RIEMBEZ_PREBUILT_OBJECTS)
  set(RIEMBEZ_SOURCES ${RIEMBEZ_PREBUILT_OBJECTS})
endif()
add_library(riembez ${RIEMBEZ_SOURCES})
add_library(riembez::riembez ALIAS riembez)
if(RIEMBEZ_FUZZ)
  # The numerics without comparison tracing: their integer compares are
  # loop bounds over matrix entries, a third of fuzz_interpolate's time
  # (perf: __sanitizer_cov_trace_cmp8) and of no use to guide the mutations,
  # which the readers' and the config's compares (traced) do. Edge coverage
  # stays everywhere.
  foreach(src ${RIEMBEZ_SOURCES})
    if(src MATCHES "/lib/src/(curves|geometry|methods|metrics)/")
      set_property(SOURCE ${src} APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
    endif()
  endforeach()
endif()
if(RIEMBEZ_PREBUILT_OBJECTS)
  set_target_properties(riembez PROPERTIES LINKER_LANGUAGE CXX)  # no source to tell it
endif()
target_include_directories(riembez PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/lib/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann_json is header-only and used in lib/src only: nothing of it is
# linked, so it is kept out of the installed link interface (a consumer of
# the static library would otherwise need nlohmann_json's package to define
# a target that adds nothing).
target_link_libraries(riembez PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> Threads::Threads Ceres::ceres
          NLopt::nlopt_cxx)
# A 0.x minor release may change the ABI (see the package version file below),
# so the shared library's soname carries major and minor: libriembez.so.0.1.
set_target_properties(riembez PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_options(riembez PRIVATE ${RIEMBEZ_WARNINGS})
if(RIEMBEZ_SANITIZE OR RIEMBEZ_FUZZ)
  # An instrumented library calls the sanitizer runtimes, so whatever links
  # it must link them too: an installed package's consumers included
  # (tests/package_test.cmake builds one without the project's flags). And
  # whatever includes its headers must be compiled with ASan too: Eigen
  # allocates through its own aligned allocator (a pointer 16 bytes into a
  # malloc block) when __SANITIZE_ADDRESS__ is defined and through plain
  # malloc otherwise, so a matrix made by the library and freed by an
  # uninstrumented consumer is a bad free (the sanitizer pass's package
  # test found it).
  target_compile_options(riembez INTERFACE -fsanitize=address,undefined)
  target_link_options(riembez INTERFACE -fsanitize=address,undefined)
endif()
if(RIEMBEZ_PYTHON AND NOT BUILD_SHARED_LIBS)
  # The Python module is a shared object that links this static library, so
  # its objects must be position-independent. One build of the library
  # serves the CLI, the tests and the module (a second, PIC-only copy would
  # double the ~10 min compile). -fno-semantic-interposition keeps the code
  # as the non-PIC build had it: calls between the library's own functions
  # may be inlined, since nothing interposes riembez's symbols.
  set_target_properties(riembez PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(riembez PRIVATE -fno-semantic-interposition)
  endif()
endif()
target_compile_definitions(riembez PRIVATE RIEMBEZ_VERSION="${PROJECT_VERSION}")
# Eigen's small helpers (EIGEN_STRONG_INLINE: the coefficient loops of
# fixed-size vectors) forced inline. GCC's default is a plain `inline`, and in
# the big generic functions of the library it gives up on inlining them: the
# Taylor2<ceres::Jet> arithmetic of the Ceres methods then calls an
# out-of-line loop for every add and multiply of a Jet's 6 lanes (msa-ceres
# on SO(8), N = 32: 16.1 s, 4.7 s forced, the same result bit for bit). Not in
# the sanitizer build, whose -Og is chosen for compile time.
if(NOT RIEMBEZ_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(riembez PRIVATE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()
# The batch SO(3) kernels (lib/src/geometry/so3_kernels*.cpp): polynomial
# arithmetic only (-fno-math-errno lets sqrt vectorise); on x86-64 a second
# build with AVX2 + FMA, chosen at run time by the CPU (so3_kernels.cpp).
set(RIEMBEZ_KERNEL_DIR ${CMAKE_SOURCE_DIR}/lib/src/geometry)
set_source_files_properties(${RIEMBEZ_KERNEL_DIR}/so3_kernels_generic.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${RIEMBEZ_KERNEL_DIR}/so3_kernels_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast;-fno-math-errno")
  target_compile_definitions(riembez PRIVATE RIEMBEZ_HAVE_AVX2_KERNELS=1)
endif()

# The command-line program, at build/bin/riembez. CLI11 is only included in
# experiments/main.cpp (its headers are slow to compile).
file(GLOB RIEMBEZ_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/experiments/*.cpp)
if(RIEMBEZ_PREBUILT_CLI_OBJECTS)
  set(RIEMBEZ_CLI_SOURCES ${RIEMBEZ_PREBUILT_CLI_OBJECTS})
endif()
add_executable(riembez_cli ${RIEMBEZ_CLI_SOURCES})
if(RIEMBEZ_PREBUILT_CLI_OBJECTS)
  set_target_properties(riembez_cli PROPERTIES LINKER_LANGUAGE CXX)
endif()
set_target_properties(riembez_cli PROPERTIES OUTPUT_NAME riembez)
target_link_libraries(riembez_cli PRIVATE riembez::riembez CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_options(riembez_cli PRIVATE ${RIEMBEZ_WARNINGS})
target_compile_definitions(riembez_cli PRIVATE RIEMBEZ_VERSION="${PROJECT_VERSION}")
# The installed CLI finds a shared libriembez beside it, in ../lib.
file(RELATIVE_PATH RIEMBEZ_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(riembez_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${RIEMBEZ_BIN_TO_LIB}")

include(cmake/install.cmake)

if(RIEMBEZ_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# In the sanitizer build the module is instrumented but /usr/bin/python3
# is not: the ASan runtime must be the first library loaded, so it and
# UBSan's are preloaded (they reach the CLI and cmake the tests start,
# which is harmless: the CLI links the same runtimes). Python's own
# allocator is switched off so that ASan sees the objects and buffers the
# bindings read. Leak detection is off for these tests only: the
# interpreter does not free its own objects at exit (thousands of reports,
# none of them riembez's); the library's leaks are checked by the C++
# tests. Appended to the caller's ASAN_OPTIONS (later options win), so
# scripts/test.sh's other options hold.
# (python/ and the guide's test in tests/ use it.)
set(RIEMBEZ_PYTHON_SANITIZER_ENV "")
set(RIEMBEZ_PYTHON_SANITIZER_ENV_MOD "")
if(RIEMBEZ_SANITIZE AND RIEMBEZ_PYTHON)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_rt
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_rt
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(asan_rt "${asan_rt}" REALPATH)
  get_filename_component(ubsan_rt "${ubsan_rt}" REALPATH)
  if(NOT EXISTS "${asan_rt}" OR NOT EXISTS "${ubsan_rt}")
    message(FATAL_ERROR "RIEMBEZ_SANITIZE with RIEMBEZ_PYTHON: cannot find the ASan/UBSan runtimes "
                        "(${CMAKE_CXX_COMPILER} -print-file-name=libasan.so gave '${asan_rt}')")
  endif()
  # RIEMBEZ_SANITIZED tells the timing-sensitive Python tests
  # (test_interrupt.py) to shrink their problems: the instrumented numerics
  # are 20-50x slower.
  set(RIEMBEZ_PYTHON_SANITIZER_ENV "LD_PRELOAD=${asan_rt}:${ubsan_rt}" "PYTHONMALLOC=malloc" "RIEMBEZ_SANITIZED=1")
  set(RIEMBEZ_PYTHON_SANITIZER_ENV_MOD "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()
if(RIEMBEZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# After tests/: python/ adds its unittest suites to ctest when tests are on.
if(RIEMBEZ_PYTHON)
  add_subdirectory(python)
endif()

# The harnesses (RIEMBEZ_FUZZ) and, with tests, their replay binaries.
if(RIEMBEZ_FUZZ OR RIEMBEZ_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
