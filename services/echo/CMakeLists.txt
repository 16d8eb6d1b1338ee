# flexmdo-echo: diagnostic service that checks a deployment end to end and is
# the reference service of the DDS tests and benchmarks.
add_library(flexmdo_echo_node node/echo_node.cpp)
add_library(flexmdo::echo_node ALIAS flexmdo_echo_node)
target_include_directories(flexmdo_echo_node PUBLIC node)
target_link_libraries(flexmdo_echo_node PUBLIC flexmdo::dds)
target_compile_options(flexmdo_echo_node PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_echo flexmdo-echo INSTALL SOURCES main.cpp
  LINK flexmdo::echo_node CLI11::CLI11)
