flexmdo_test_program(panel_io_test SOURCES panel_io_test.cpp
  LINK flexmdo::panel_io)
flexmdo_add_test(NAME panel_io AREA panel KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:panel_io_test>)
