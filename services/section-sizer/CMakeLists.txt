# flexmdo-section-sizer (issue 5): the frame-pitch loop along the aft
# fuselage (the thin-walled section analysis is the shared domain's), and the service.
flexmdo_core_library(flexmdo_section_core
  SOURCES core/src/section_sizing.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util flexmdo::domain PRIVATE NLopt::nlopt Threads::Threads)
target_include_directories(flexmdo_section_core PUBLIC core/include)

flexmdo_test_program(section_core_test SOURCES core/tests/section_sizing_test.cpp
  LINK flexmdo::section_core flexmdo::panel_core)
flexmdo_add_test(NAME section_core AREA section KIND unit TIMEOUT 120 COMMAND $<TARGET_FILE:section_core_test>)

add_library(flexmdo_section_node node/section_node.cpp)
add_library(flexmdo::section_node ALIAS flexmdo_section_node)
target_include_directories(flexmdo_section_node PUBLIC node)
target_link_libraries(flexmdo_section_node PUBLIC flexmdo::section_core flexmdo::translate_section flexmdo::panel_io flexmdo::loads_case
  flexmdo::dds nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_section_node PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_section_sizer flexmdo-section-sizer INSTALL SOURCES main.cpp LINK flexmdo::section_node CLI11::CLI11)
