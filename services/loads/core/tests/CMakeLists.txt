flexmdo_executable(loads_core_test loads_core_test SOURCES loads_core_test.cpp
  LINK flexmdo::loads_core GTest::gtest_main)
set_target_properties(loads_core_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
flexmdo_add_test(NAME loads_core AREA loads KIND unit TIMEOUT 300 COMMAND $<TARGET_FILE:loads_core_test>)
