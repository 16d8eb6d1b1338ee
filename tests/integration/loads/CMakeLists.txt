flexmdo_executable(loads_service_test loads_service_test SOURCES loads_service_test.cpp
  LINK flexmdo::loads_node flexmdo::test_support GTest::gtest_main)
set_target_properties(loads_service_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(loads_service_test flexmdo_loads)
flexmdo_add_test(NAME loads_service_dds AREA loads KIND integration TIMEOUT 240
  COMMAND $<TARGET_FILE:loads_service_test>)
