# The DDS layer every service node uses: participants from XML profiles,
# typed writers/readers, request/reply, service status, shutdown.
add_library(flexmdo_dds
  src/participant.cpp src/entities.cpp src/status.cpp src/request_reply.cpp
  src/shutdown.cpp src/validate.cpp)
add_library(flexmdo::dds ALIAS flexmdo_dds)
target_include_directories(flexmdo_dds PUBLIC include)
target_link_libraries(flexmdo_dds PUBLIC flexmdo::idl flexmdo::util fastrtps fastcdr Threads::Threads)
target_compile_options(flexmdo_dds PRIVATE ${FLEXMDO_WARNINGS})
# The default profiles travel with the executables: build/share/flexmdo/profiles
# beside build/bin (and build/tests), <prefix>/share/flexmdo/profiles when
# installed; found relative to the running executable, so a build or an
# installed tree can be moved (no absolute path is compiled in).
foreach(profile qos.xml loopback.xml network.xml)
  configure_file(${PROJECT_SOURCE_DIR}/deploy/profiles/${profile}
                 ${PROJECT_BINARY_DIR}/share/flexmdo/profiles/${profile} COPYONLY)
  install(FILES ${PROJECT_SOURCE_DIR}/deploy/profiles/${profile} DESTINATION share/flexmdo/profiles)
endforeach()

flexmdo_test_program(dds_unit_test SOURCES tests/dds_unit_test.cpp
  LINK flexmdo::dds)
flexmdo_add_test(NAME dds_unit AREA dds KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:dds_unit_test>)
