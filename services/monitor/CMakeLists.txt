# flexmdo-monitor (issue 7, first part): a subscriber-only view of a running system.
flexmdo_executable(flexmdo_monitor flexmdo-monitor INSTALL SOURCES main.cpp
  LINK flexmdo::loads_node flexmdo::dds CLI11::CLI11 nlohmann_json::nlohmann_json)
