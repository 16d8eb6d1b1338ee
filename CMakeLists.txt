# flexmdo: distributed MDO of flexible aircraft over DDS.
cmake_minimum_required(VERSION 3.25)
project(flexmdo VERSION 0.5.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(FLEXMDO_BENCH_DIR ${PROJECT_BINARY_DIR}/bench)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/common/cmake)
include(FlexmdoDependencies)
include(FlexmdoTargets)
include(FlexmdoIdl)

enable_testing()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tests)
