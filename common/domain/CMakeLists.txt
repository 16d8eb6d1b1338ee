# The shared domain vocabulary (issue 13): plain types and the geometry every
# discipline speaks: internal loads in one order, DOF labels, structural
# matrices, the fuselage outline and its thin-walled section, materials, the
# panel (spec, design, equivalent, concept) and the section design. No DDS,
# no files; cores link it instead of each other.
flexmdo_core_library(flexmdo_domain
  CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/thin_walled.cpp src/outline.cpp src/materials.cpp src/panel.cpp src/structural.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util)
target_include_directories(flexmdo_domain PUBLIC include)

flexmdo_test_program(domain_test SOURCES tests/thin_walled_test.cpp tests/work_split_test.cpp LINK flexmdo::domain)
flexmdo_add_test(NAME domain_thin_walled AREA section KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:domain_test>)
