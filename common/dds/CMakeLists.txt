# The DDS layer every service node uses: participants from XML profiles,
# typed writers/readers, request/reply, service status, shutdown.
add_library(flexmdo_dds
  src/participant.cpp src/entities.cpp src/status.cpp src/request_reply.cpp
  src/shutdown.cpp src/validate.cpp)
add_library(flexmdo::dds ALIAS flexmdo_dds)
target_include_directories(flexmdo_dds PUBLIC include)
target_link_libraries(flexmdo_dds PUBLIC flexmdo::idl flexmdo::util fastrtps fastcdr Threads::Threads)
target_compile_options(flexmdo_dds PRIVATE ${FLEXMDO_WARNINGS})
target_compile_definitions(flexmdo_dds PRIVATE
  FLEXMDO_DEFAULT_PROFILES_FILES="${PROJECT_SOURCE_DIR}/deploy/profiles/qos.xml:${PROJECT_SOURCE_DIR}/deploy/profiles/loopback.xml")

flexmdo_test_program(dds_unit_test SOURCES tests/dds_unit_test.cpp
  LINK flexmdo::dds)
flexmdo_add_test(NAME dds_unit AREA dds KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:dds_unit_test>)
