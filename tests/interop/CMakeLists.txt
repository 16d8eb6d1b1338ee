# Interoperability with another vendor's DDS (Cyclone DDS, Debian package
# cyclonedds-dev): a C program built from the same IDL with Cyclone's idlc
# reads a Fast DDS state sample as a late joiner and calls flexmdo-echo.
find_package(CycloneDDS QUIET)
find_program(FLEXMDO_CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT FLEXMDO_CYCLONE_IDLC)
  # Never left out silently: the test is there and fails, saying what to install.
  message(WARNING "flexmdo: Cyclone DDS or its idlc not found (deploy/setup installs cyclonedds-dev and "
                  "cyclonedds-tools): the interop test will fail")
  flexmdo_add_test(NAME dds_interop_cyclone AREA dds KIND integration TIMEOUT 10
    COMMAND sh -c "echo 'dds_interop_cyclone: Cyclone DDS (cyclonedds-dev) or its idlc (cyclonedds-tools) is missing: run deploy/setup' >&2; exit 1")
  return()
endif()
enable_language(C)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
file(MAKE_DIRECTORY ${gen})
set(idl_stems header structural echo)
set(c_sources)
foreach(stem ${idl_stems})
  add_custom_command(OUTPUT ${gen}/${stem}.c ${gen}/${stem}.h
    COMMAND ${FLEXMDO_CYCLONE_IDLC} -I ${PROJECT_SOURCE_DIR}/idl ${PROJECT_SOURCE_DIR}/idl/${stem}.idl
    WORKING_DIRECTORY ${gen}
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${stem}.idl
    COMMENT "Cyclone idlc ${stem}.idl" VERBATIM)
  list(APPEND c_sources ${gen}/${stem}.c)
endforeach()
add_executable(cyclone_peer cyclone_peer.c ${c_sources})
target_include_directories(cyclone_peer PRIVATE ${gen})
target_link_libraries(cyclone_peer PRIVATE CycloneDDS::ddsc)
target_compile_options(cyclone_peer PRIVATE -w)
set_target_properties(cyclone_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

flexmdo_add_test(NAME dds_interop_cyclone AREA dds KIND integration TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop.sh $<TARGET_FILE:cyclone_peer>
  ENV "CYCLONEDDS_URI=file://${CMAKE_CURRENT_SOURCE_DIR}/cyclone-loopback.xml")
