flexmdo_executable(panel_service_test panel_service_test SOURCES panel_service_test.cpp
  LINK flexmdo::panel_node flexmdo::test_support GTest::gtest_main)
set_target_properties(panel_service_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_dependencies(panel_service_test flexmdo_panel_sizer)
flexmdo_add_test(NAME panel_service_dds AREA panel KIND integration TIMEOUT 120
  COMMAND $<TARGET_FILE:panel_service_test>)
