# flexmdo-orchestrator (issue 7): the closed loop loads -> sections ->
# condensation -> loads, the study record and its outputs.
flexmdo_core_library(flexmdo_orchestrator_core
  SOURCES core/src/loop.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util flexmdo::domain)
target_include_directories(flexmdo_orchestrator_core PUBLIC core/include)

flexmdo_test_program(orchestrator_core_test SOURCES core/tests/loop_test.cpp LINK flexmdo::orchestrator_core)
flexmdo_add_test(NAME orchestrator_core AREA orchestrator KIND unit TIMEOUT 60
  COMMAND $<TARGET_FILE:orchestrator_core_test>)

add_library(flexmdo_orchestrator_node node/disciplines.cpp node/study.cpp node/study_record.cpp node/outputs.cpp
  node/plots.cpp node/orchestrator_node.cpp)
add_library(flexmdo::orchestrator_node ALIAS flexmdo_orchestrator_node)
target_include_directories(flexmdo_orchestrator_node PUBLIC node)
target_link_libraries(flexmdo_orchestrator_node PUBLIC flexmdo::orchestrator_core flexmdo::loads_node
  flexmdo::section_node flexmdo::condensation_node flexmdo::watch flexmdo::dds nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3)
target_compile_options(flexmdo_orchestrator_node PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_orchestrator flexmdo-orchestrator INSTALL SOURCES main.cpp
  LINK flexmdo::orchestrator_node CLI11::CLI11)

flexmdo_test_program(orchestrator_node_test SOURCES node/tests/orchestrator_node_test.cpp
  LINK flexmdo::orchestrator_node flexmdo::test_support SQLite::SQLite3)
flexmdo_add_test(NAME orchestrator_node AREA orchestrator KIND unit TIMEOUT 300
  COMMAND $<TARGET_FILE:orchestrator_node_test>)
