flexmdo_test_program(section_service_test SOURCES section_service_test.cpp
  LINK flexmdo::section_node flexmdo::test_support DEPENDS flexmdo_section_sizer flexmdo_panel_sizer flexmdo_condensation flexmdo_condensation_beam)
flexmdo_add_test(NAME section_service_dds AREA section KIND integration TIMEOUT 300
  COMMAND $<TARGET_FILE:section_service_test> --gtest_filter=SectionService.*)
# The paper's example (Table 3) on examples/bizjet.yaml, through the
# executables: flexmdo-loads analyze, then flexmdo-section-sizer size.
flexmdo_add_test(NAME section_paper_example AREA section KIND integration TIMEOUT 1200
  COMMAND $<TARGET_FILE:section_service_test> --gtest_filter=PaperExample.*)
