# flexmdo-condensation (issue 6): shell model of the aft fuselage and its
# static condensation to the loads model's beam DOFs.
flexmdo_core_library(flexmdo_condensation_core
  SOURCES core/src/shell.cpp core/src/condense.cpp core/src/beam.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util flexmdo::domain)
target_include_directories(flexmdo_condensation_core PUBLIC core/include)

flexmdo_test_program(condensation_core_test SOURCES core/tests/condensation_core_test.cpp
  LINK flexmdo::condensation_core)
flexmdo_add_test(NAME condensation_core AREA condensation KIND unit TIMEOUT 300
  COMMAND $<TARGET_FILE:condensation_core_test>)

add_library(flexmdo_condensation_node node/condensation_node.cpp)
add_library(flexmdo::condensation_node ALIAS flexmdo_condensation_node)
target_include_directories(flexmdo_condensation_node PUBLIC node)
target_link_libraries(flexmdo_condensation_node PUBLIC flexmdo::condensation_core flexmdo::translate_condensation flexmdo::yaml
  flexmdo::dds nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_condensation_node PRIVATE ${FLEXMDO_WARNINGS})

# The offline commands read the aircraft (its aft fuselage stations) with
# the loads case reader; the node does not.
flexmdo_executable(flexmdo_condensation flexmdo-condensation INSTALL SOURCES main.cpp
  LINK flexmdo::condensation_node flexmdo::loads_case CLI11::CLI11)
# The alternate implementation: same topics and types, thin-walled beam theory.
flexmdo_executable(flexmdo_condensation_beam flexmdo-condensation-beam INSTALL SOURCES main.cpp
  LINK flexmdo::condensation_node flexmdo::loads_case CLI11::CLI11)
target_compile_definitions(flexmdo_condensation_beam PRIVATE FLEXMDO_CONDENSATION_BEAM=1)
