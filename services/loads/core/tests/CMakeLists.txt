flexmdo_test_program(loads_core_test SOURCES loads_core_test.cpp vortex_lattice_test.cpp stick_model_test.cpp polyline_axis_test.cpp stick_aircraft_test.cpp
  LINK flexmdo::loads_core flexmdo::loads_case)
flexmdo_add_test(NAME loads_core AREA loads KIND unit TIMEOUT 300 COMMAND $<TARGET_FILE:loads_core_test>)
