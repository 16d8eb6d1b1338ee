flexmdo_executable(loads_node_test loads_node_test SOURCES loads_node_test.cpp
  LINK flexmdo::loads_node GTest::gtest_main)
set_target_properties(loads_node_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
flexmdo_add_test(NAME loads_node AREA loads KIND unit TIMEOUT 120 COMMAND $<TARGET_FILE:loads_node_test>)
