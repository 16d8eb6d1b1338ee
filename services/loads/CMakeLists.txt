# flexmdo-loads: flexible-aircraft trim, discrete gust response and internal loads.
flexmdo_core_library(flexmdo_loads_core
  SOURCES core/src/model.cpp core/src/gust.cpp core/src/structure.cpp core/src/lqr.cpp
          core/src/analysis.cpp core/src/case_file.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial yaml-cpp)
target_include_directories(flexmdo_loads_core PUBLIC core/include)

add_subdirectory(core/tests)
