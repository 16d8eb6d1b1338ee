flexmdo_test_program(condensation_service_test SOURCES condensation_service_test.cpp
  LINK flexmdo::condensation_node flexmdo::test_support DEPENDS flexmdo_condensation flexmdo_condensation_beam)
flexmdo_add_test(NAME condensation_service_dds AREA condensation KIND integration TIMEOUT 180
  COMMAND $<TARGET_FILE:condensation_service_test>)
