flexmdo_test_program(panel_node_test SOURCES panel_node_test.cpp
  LINK flexmdo::panel_node)
flexmdo_add_test(NAME panel_node AREA panel KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:panel_node_test>)
