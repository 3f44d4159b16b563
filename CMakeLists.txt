cmake_minimum_required(VERSION 3.16)
project(pbvs_dekf VERSION 0.1.0 LANGUAGES C CXX)

# Release unless told otherwise: the estimator's speed targets are measured optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(PBVS_BUILD_TESTS "Build the gtest suite" ON)
option(PBVS_BUILD_BENCH "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_io visp_vs visp_gui visp_blob visp_detection visp_sensor)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_package(Java COMPONENTS Development)

add_compile_options(-Wall -Wextra)
# Third-party headers for every target (ours are found as "folder/file.h" under lib/, and
# "sim/..." under the project root).
include_directories(SYSTEM ${VISP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

add_subdirectory(lcm_types)
add_subdirectory(lib)
add_subdirectory(sim)
add_subdirectory(app)

if(PBVS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
