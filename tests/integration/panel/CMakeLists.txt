flexmdo_test_program(panel_service_test SOURCES panel_service_test.cpp
  LINK flexmdo::panel_node flexmdo::test_support DEPENDS flexmdo_panel_sizer)
flexmdo_add_test(NAME panel_service_dds AREA panel KIND integration TIMEOUT 120
  COMMAND $<TARGET_FILE:panel_service_test>)
# AWorkerOfTwoThreadsSizesARequestsPanelsAtOnce checks that the worker's two
# threads compute at once (their solve times add up to more than 1.4 times
# the call): with another test on the second core they cannot.
set_tests_properties(panel_service_dds PROPERTIES RUN_SERIAL TRUE)
