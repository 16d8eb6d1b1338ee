flexmdo_test_program(monitor_test SOURCES monitor_test.cpp
  LINK flexmdo::loads_node flexmdo::test_support DEPENDS flexmdo_monitor flexmdo_loads flexmdo_panel_sizer)
flexmdo_add_test(NAME monitor_dds AREA monitor KIND integration TIMEOUT 180 COMMAND $<TARGET_FILE:monitor_test>)
