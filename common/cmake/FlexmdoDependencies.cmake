# Finds every third-party package from its Debian package, and names the
# Debian package to install when one is missing (deploy/setup installs all).
include_guard(GLOBAL)

macro(flexmdo_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR
      "flexmdo needs ${pkg} (Debian package '${debian}'), which CMake did not find.\n"
      "Install it with: apt-get install -y ${debian}   (or run deploy/setup, which installs everything).")
  endif()
endmacro()

flexmdo_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
flexmdo_require(fastcdr libfastcdr-dev)
flexmdo_require(fastrtps libfastrtps-dev)
flexmdo_require(SUNDIALS libsundials-dev)
flexmdo_require(NLopt libnlopt-cxx-dev)
flexmdo_require(yaml-cpp libyaml-cpp-dev)
flexmdo_require(CLI11 libcli11-dev)
flexmdo_require(nlohmann_json nlohmann-json3-dev)
flexmdo_require(SQLite3 libsqlite3-dev)
flexmdo_require(GTest libgtest-dev)
find_package(Threads REQUIRED)
# Spectra (header-only): sparse eigenvalues on Eigen matrices.
find_path(FLEXMDO_SPECTRA_INCLUDE_DIR Spectra/SymGEigsShiftSolver.h)
if(NOT FLEXMDO_SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR "flexmdo needs Spectra (Debian package 'libspectra-dev'), whose headers CMake did not find.\n"
    "Install it with: apt-get install -y libspectra-dev   (or run deploy/setup, which installs everything).")
endif()
add_library(flexmdo_spectra INTERFACE)
target_include_directories(flexmdo_spectra SYSTEM INTERFACE ${FLEXMDO_SPECTRA_INCLUDE_DIR})
target_link_libraries(flexmdo_spectra INTERFACE Eigen3::Eigen)
add_library(Spectra::Spectra ALIAS flexmdo_spectra)

if(fastrtps_VERSION VERSION_LESS 2.9 OR fastrtps_VERSION VERSION_GREATER_EQUAL 3.0)
  message(FATAL_ERROR "flexmdo is written for Fast DDS 2.9.x (Debian 12 libfastrtps-dev); found ${fastrtps_VERSION}.")
endif()
if(SUNDIALS_VERSION VERSION_LESS 6.0)
  message(FATAL_ERROR "flexmdo needs SUNDIALS >= 6 (SUNContext API); found ${SUNDIALS_VERSION}.")
endif()

find_program(FLEXMDO_FASTDDSGEN fastddsgen)
if(NOT FLEXMDO_FASTDDSGEN)
  message(FATAL_ERROR
    "flexmdo needs fastddsgen (Debian package 'fastddsgen') to compile idl/*.idl.\n"
    "Install it with: apt-get install -y fastddsgen   (or run deploy/setup).")
endif()
message(STATUS "flexmdo: Fast DDS ${fastrtps_VERSION}, Fast CDR ${fastcdr_VERSION}, SUNDIALS ${SUNDIALS_VERSION}, NLopt ${NLopt_VERSION}, Eigen ${Eigen3_VERSION}")
