# A separate project that uses an installed riembez the way a user would:
# find_package and the imported target, nothing from riembez's source tree.
# tests/package_test.cmake configures it against a scratch install.
cmake_minimum_required(VERSION 3.20)
project(riembez_package_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The test also asks for versions the package must refuse (0.2, 1.0).
set(RIEMBEZ_REQUESTED_VERSION 0.1 CACHE STRING "the version asked of find_package(riembez)")
find_package(riembez ${RIEMBEZ_REQUESTED_VERSION} REQUIRED)
message(STATUS "riembez ${riembez_VERSION} from ${riembez_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE riembez::riembez)
