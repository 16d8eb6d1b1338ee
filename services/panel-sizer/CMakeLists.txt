# flexmdo-panel-sizer: composite panel analysis and sizing (issue 4): the
# core (laminates, failure, buckling, both concepts' sizing, the equivalent
# panel, a threaded batch sizer), its translators and files, and the service.
flexmdo_core_library(flexmdo_panel_core
  SOURCES core/src/laminate.cpp core/src/buckling.cpp core/src/sizing.cpp core/src/trust_region.cpp core/src/batch.cpp
  LINK PUBLIC Eigen3::Eigen flexmdo::util flexmdo::domain PRIVATE NLopt::nlopt Threads::Threads)
target_include_directories(flexmdo_panel_core PUBLIC core/include)

flexmdo_test_program(panel_core_test SOURCES core/tests/panel_core_test.cpp
  LINK flexmdo::panel_core NLopt::nlopt)
flexmdo_add_test(NAME panel_core AREA panel KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:panel_core_test>)

# The panel discipline's files (no DDS entity): what the
# section sizer and the condensation use of it.
add_library(flexmdo_panel_io io/panel_io.cpp)
add_library(flexmdo::panel_io ALIAS flexmdo_panel_io)
target_include_directories(flexmdo_panel_io PUBLIC io)
target_link_libraries(flexmdo_panel_io PUBLIC flexmdo::panel_core flexmdo::translate flexmdo::yaml nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_panel_io PRIVATE ${FLEXMDO_WARNINGS})

add_library(flexmdo_panel_node node/panel_node.cpp)
add_library(flexmdo::panel_node ALIAS flexmdo_panel_node)
target_include_directories(flexmdo_panel_node PUBLIC node)
target_link_libraries(flexmdo_panel_node PUBLIC flexmdo::panel_io flexmdo::dds)
target_compile_options(flexmdo_panel_node PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_panel_sizer flexmdo-panel-sizer INSTALL SOURCES main.cpp LINK flexmdo::panel_node CLI11::CLI11)
