# flexmdo-section-sizer (issue 5). This version has the verified thin-walled
# section analysis core; the frame-pitch loop and the service follow.
flexmdo_core_library(flexmdo_section_core SOURCES core/src/section_analysis.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util)
target_include_directories(flexmdo_section_core PUBLIC core/include)

flexmdo_executable(section_core_test section_core_test SOURCES core/tests/section_core_test.cpp
  LINK flexmdo::section_core GTest::gtest_main)
set_target_properties(section_core_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
flexmdo_add_test(NAME section_core AREA section KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:section_core_test>)
