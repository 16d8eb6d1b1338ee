# The one place where domain types and IDL types are translated (issue 13):
# one to_idl and one from_idl per IDL type. Links the generated IDL types
# and the domain, no DDS entity.
add_library(flexmdo_translate src/idl.cpp)
add_library(flexmdo::translate ALIAS flexmdo_translate)
target_include_directories(flexmdo_translate PUBLIC include)
target_link_libraries(flexmdo_translate PUBLIC flexmdo::domain flexmdo::idl)
target_compile_options(flexmdo_translate PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_test_program(translate_test SOURCES tests/translate_test.cpp LINK flexmdo::translate)
flexmdo_add_test(NAME translate_round_trip AREA dds KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:translate_test>)

# One library per discipline IDL file, so a node links only the cores its
# own types need (the condensation does not link CVODE).
add_library(flexmdo_translate_loads src/loads.cpp)
add_library(flexmdo::translate_loads ALIAS flexmdo_translate_loads)
target_link_libraries(flexmdo_translate_loads PUBLIC flexmdo::translate flexmdo::loads_core PRIVATE flexmdo::loads_case flexmdo::dds)
target_compile_options(flexmdo_translate_loads PRIVATE ${FLEXMDO_WARNINGS})

add_library(flexmdo_translate_section src/section.cpp)
add_library(flexmdo::translate_section ALIAS flexmdo_translate_section)
target_link_libraries(flexmdo_translate_section PUBLIC flexmdo::translate flexmdo::section_core)
target_compile_options(flexmdo_translate_section PRIVATE ${FLEXMDO_WARNINGS})

add_library(flexmdo_translate_condensation src/condensation.cpp)
add_library(flexmdo::translate_condensation ALIAS flexmdo_translate_condensation)
target_link_libraries(flexmdo_translate_condensation PUBLIC flexmdo::translate flexmdo::condensation_core)
target_compile_options(flexmdo_translate_condensation PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_test_program(translate_requests_test SOURCES tests/translate_requests_test.cpp
  LINK flexmdo::translate_section flexmdo::translate_condensation)
flexmdo_add_test(NAME translate_requests AREA section KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:translate_requests_test>)
