flexmdo_test_program(loads_node_test SOURCES loads_node_test.cpp
  LINK flexmdo::loads_node)
flexmdo_add_test(NAME loads_node AREA loads KIND unit TIMEOUT 120 COMMAND $<TARGET_FILE:loads_node_test>)
