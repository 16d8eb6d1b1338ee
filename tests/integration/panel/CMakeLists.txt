flexmdo_test_program(panel_service_test SOURCES panel_service_test.cpp
  LINK flexmdo::panel_node flexmdo::test_support DEPENDS flexmdo_panel_sizer)
flexmdo_add_test(NAME panel_service_dds AREA panel KIND integration TIMEOUT 120
  COMMAND $<TARGET_FILE:panel_service_test>)
