# One helper per kind of target, so every component is built the same way.
include_guard(GLOBAL)

set(FLEXMDO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# flexmdo_core_library(<name> SOURCES ... LINK ... [CORE_DIR dir]): a physics
# core (or the shared domain library). A core knows nothing of DDS, of files
# or of another discipline's core: the build fails if one of its sources or
# headers (core/include, or CORE_DIR) includes a DDS, generated IDL or YAML
# header, or a header of another core (flexmdo/<discipline>/); the shared
# types are flexmdo/domain/.
function(flexmdo_core_library name)
  cmake_parse_arguments(ARG "" "CORE_DIR" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_CORE_DIR)
    set(ARG_CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
  endif()
  string(REGEX REPLACE "^flexmdo_" "" alias ${name})
  string(REGEX REPLACE "_(core|model)$" "" own ${alias})
  file(GLOB_RECURSE headers ${ARG_CORE_DIR}/*.hpp)
  foreach(src ${ARG_SOURCES} ${headers})
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    file(READ ${src} text)
    if(text MATCHES "#include[ \t]*[<\"](fastdds|fastrtps|fastcdr)/" OR text MATCHES "PubSubTypes\\.h")
      message(FATAL_ERROR "${src}: a core must not include DDS or generated IDL headers; move the DDS code to the node.")
    endif()
    if(text MATCHES "#include[ \t]*[<\"](yaml-cpp/|flexmdo/util/yaml_reader)")
      message(FATAL_ERROR "${src}: a core reads no file: YAML belongs to the case readers (e.g. flexmdo::loads_case).")
    endif()
    string(REGEX MATCHALL "#include[ \t]*\"flexmdo/[a-z_]+/" included "${text}")
    foreach(inc ${included})
      string(REGEX REPLACE ".*flexmdo/([a-z_]+)/$" "\\1" dir "${inc}")
      if(NOT dir STREQUAL own AND NOT dir STREQUAL "domain" AND NOT dir STREQUAL "util")
        message(FATAL_ERROR "${src}: the ${own} core includes flexmdo/${dir}/: a core speaks the shared types "
                            "(flexmdo/domain/) and never includes another discipline's core.")
      endif()
    endforeach()
  endforeach()
  add_library(${name} ${ARG_SOURCES})
  add_library(flexmdo::${alias} ALIAS ${name})
  target_compile_options(${name} PRIVATE ${FLEXMDO_WARNINGS})
  target_link_libraries(${name} ${ARG_LINK})
endfunction()

# flexmdo_executable(<target> <output-name> SOURCES ... LINK ... [INSTALL])
# INSTALL: `cmake --install` puts it in <prefix>/bin (services and tools;
# benchmarks and tests stay in the build tree).
function(flexmdo_executable target output)
  cmake_parse_arguments(ARG "INSTALL" "" "SOURCES;LINK" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output})
  target_compile_options(${target} PRIVATE ${FLEXMDO_WARNINGS})
  target_link_libraries(${target} PRIVATE ${ARG_LINK})
  if(ARG_INSTALL)
    install(TARGETS ${target} RUNTIME DESTINATION bin)
  endif()
endfunction()

# flexmdo_test_program(<target> SOURCES ... LINK ... [DEPENDS targets...]):
# a GoogleTest program in build/tests; DEPENDS names executables it starts.
function(flexmdo_test_program target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK;DEPENDS" ${ARGN})
  flexmdo_executable(${target} ${target} SOURCES ${ARG_SOURCES} LINK ${ARG_LINK} GTest::gtest_main)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(ARG_DEPENDS)
    add_dependencies(${target} ${ARG_DEPENDS})
  endif()
endfunction()

# Every test gets its own DDS domain id, so tests that run at the same time
# (ctest -j) never see each other's participants (SHM is not isolated).
set_property(GLOBAL PROPERTY FLEXMDO_NEXT_DOMAIN 10)

# flexmdo_add_test(NAME <n> AREA <area> KIND <unit|integration> COMMAND ... [TIMEOUT s] [ENV ...])
# AREA is one of dds loads panel section condensation orchestrator monitor.
function(flexmdo_add_test)
  cmake_parse_arguments(ARG "" "NAME;AREA;KIND;TIMEOUT" "COMMAND;ENV;LABELS" ${ARGN})
  set(areas dds loads panel section condensation orchestrator monitor dashboard)
  foreach(label IN LISTS ARG_LABELS)
    if(NOT label MATCHES "^(security|reliability)$")
      message(FATAL_ERROR "flexmdo_add_test(${ARG_NAME}): LABELS '${label}' must be security or reliability")
    endif()
  endforeach()
  if(NOT ARG_AREA IN_LIST areas)
    message(FATAL_ERROR "flexmdo_add_test(${ARG_NAME}): AREA '${ARG_AREA}' is not one of ${areas}")
  endif()
  if(NOT ARG_KIND MATCHES "^(unit|integration)$")
    message(FATAL_ERROR "flexmdo_add_test(${ARG_NAME}): KIND '${ARG_KIND}' must be unit or integration")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  get_property(domain GLOBAL PROPERTY FLEXMDO_NEXT_DOMAIN)
  math(EXPR next "${domain} + 1")
  set_property(GLOBAL PROPERTY FLEXMDO_NEXT_DOMAIN ${next})
  add_test(NAME ${ARG_NAME} COMMAND ${ARG_COMMAND})
  set_tests_properties(${ARG_NAME} PROPERTIES
    LABELS "${ARG_AREA};${ARG_KIND};${ARG_LABELS}"
    TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "FLEXMDO_DOMAIN_ID=${domain};FLEXMDO_BIN_DIR=${PROJECT_BINARY_DIR}/bin;FLEXMDO_SOURCE_DIR=${PROJECT_SOURCE_DIR};${ARG_ENV}")
endfunction()
