flexmdo_test_program(loads_service_test SOURCES loads_service_test.cpp
  LINK flexmdo::loads_node flexmdo::test_support DEPENDS flexmdo_loads)
flexmdo_add_test(NAME loads_service_dds AREA loads KIND integration TIMEOUT 240
  COMMAND $<TARGET_FILE:loads_service_test>)
