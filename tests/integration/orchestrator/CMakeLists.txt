flexmdo_test_program(orchestrator_test SOURCES orchestrator_test.cpp
  LINK flexmdo::test_support flexmdo::yaml nlohmann_json::nlohmann_json
  DEPENDS flexmdo_orchestrator flexmdo_loads flexmdo_panel_sizer flexmdo_section_sizer flexmdo_condensation
          flexmdo_condensation_beam flexmdo_monitor)
flexmdo_add_test(NAME orchestrator_study_dds AREA orchestrator KIND integration TIMEOUT 900
  COMMAND $<TARGET_FILE:orchestrator_test> --gtest_filter=StudyOverDds.*)
flexmdo_add_test(NAME orchestrator_worker_loss AREA orchestrator KIND integration TIMEOUT 600
  COMMAND $<TARGET_FILE:orchestrator_test> --gtest_filter=StudyWorkerLoss.*)

flexmdo_test_program(mutation_test SOURCES mutation_test.cpp
  LINK flexmdo::test_support flexmdo::yaml
  DEPENDS flexmdo_orchestrator flexmdo_panel_sizer)
flexmdo_add_test(NAME orchestrator_input_mutations AREA orchestrator KIND integration LABELS reliability security
  TIMEOUT 600 COMMAND $<TARGET_FILE:mutation_test> --gtest_filter=Mutations.CaseFile*)
flexmdo_add_test(NAME panel_input_mutations AREA panel KIND integration LABELS reliability security
  TIMEOUT 300 COMMAND $<TARGET_FILE:mutation_test> --gtest_filter=Mutations.PanelsFile*)

flexmdo_test_program(fault_injection_test SOURCES fault_injection_test.cpp
  LINK flexmdo::test_support flexmdo::yaml flexmdo::dds nlohmann_json::nlohmann_json
  DEPENDS flexmdo_orchestrator flexmdo_loads flexmdo_panel_sizer flexmdo_section_sizer flexmdo_condensation)
foreach(kind Loads PanelSizer SectionSizer Condensation)
  flexmdo_add_test(NAME orchestrator_kill_${kind}_worker AREA orchestrator KIND integration LABELS reliability
    TIMEOUT 600 COMMAND $<TARGET_FILE:fault_injection_test> --gtest_filter=FaultInjection.${kind}WorkerKilledMidRequest)
  set_tests_properties(orchestrator_kill_${kind}_worker PROPERTIES RUN_SERIAL TRUE)
endforeach()
