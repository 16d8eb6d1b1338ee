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
