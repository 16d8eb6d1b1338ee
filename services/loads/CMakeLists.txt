# flexmdo-loads: flexible-aircraft trim, discrete gust response and internal loads.
# The aircraft as plain data (model.hpp) and its validation: what a case
# reader and a discipline that only needs the aircraft's stations link, with
# no integrator or optimiser.
flexmdo_core_library(flexmdo_loads_model
  SOURCES core/src/model.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util flexmdo::domain)
target_include_directories(flexmdo_loads_model PUBLIC core/include)
# The analysis: structure, aerodynamics, trim, gusts (CVODE).
flexmdo_core_library(flexmdo_loads_core
  SOURCES core/src/gust.cpp core/src/structure.cpp core/src/lqr.cpp
          core/src/analysis.cpp core/src/vortex_lattice.cpp core/src/stick_fe.cpp
          core/src/stick_structure.cpp core/src/bulk_data_export.cpp
  LINK PUBLIC flexmdo::loads_model PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial Spectra::Spectra)

# The loads part of a case file (YAML): outside the core, which reads no file.
add_library(flexmdo_loads_case case/src/case_file.cpp case/src/bulk_data.cpp)
add_library(flexmdo::loads_case ALIAS flexmdo_loads_case)
target_include_directories(flexmdo_loads_case PUBLIC case/include)
target_link_libraries(flexmdo_loads_case PUBLIC flexmdo::loads_model flexmdo::yaml)
target_compile_options(flexmdo_loads_case PRIVATE ${FLEXMDO_WARNINGS})

add_library(flexmdo_loads_node node/loads_node.cpp)
add_library(flexmdo::loads_node ALIAS flexmdo_loads_node)
target_include_directories(flexmdo_loads_node PUBLIC node)
target_link_libraries(flexmdo_loads_node PUBLIC flexmdo::loads_core flexmdo::loads_case flexmdo::translate_loads flexmdo::dds nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_loads_node PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_loads flexmdo-loads INSTALL SOURCES main.cpp LINK flexmdo::loads_node CLI11::CLI11)

add_subdirectory(core/tests)
add_subdirectory(node/tests)
