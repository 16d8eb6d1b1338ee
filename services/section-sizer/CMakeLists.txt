# flexmdo-section-sizer (issue 5). This version has the verified thin-walled
# section analysis core; the frame-pitch loop and the service follow.
flexmdo_core_library(flexmdo_section_core SOURCES core/src/section_analysis.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util)
target_include_directories(flexmdo_section_core PUBLIC core/include)

flexmdo_test_program(section_core_test SOURCES core/tests/section_core_test.cpp
  LINK flexmdo::section_core)
flexmdo_add_test(NAME section_core AREA section KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:section_core_test>)
