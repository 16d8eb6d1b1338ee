# flexmdo-monitor (issue 7, first part): a subscriber-only view of a running system.
# flexmdo::watch: what a watcher shows (samples as JSON, one formatting of
# each quantity), shared by the monitor and the dashboard.
add_library(flexmdo_watch watch/watch.cpp)
add_library(flexmdo::watch ALIAS flexmdo_watch)
target_include_directories(flexmdo_watch PUBLIC watch)
target_link_libraries(flexmdo_watch PUBLIC flexmdo::idl flexmdo::domain nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_watch PRIVATE ${FLEXMDO_WARNINGS})

flexmdo_executable(flexmdo_monitor flexmdo-monitor INSTALL SOURCES main.cpp
  LINK flexmdo::loads_node flexmdo::watch flexmdo::dds CLI11::CLI11 nlohmann_json::nlohmann_json)
