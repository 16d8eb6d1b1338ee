# IDL types of flexmdo, compiled by fastddsgen into the build tree.
flexmdo_idl_library(flexmdo_idl IDL
  header.idl status.idl structural.idl echo.idl loads.idl panel.idl section.idl condensation.idl orchestrator.idl)
add_library(flexmdo::idl ALIAS flexmdo_idl)
