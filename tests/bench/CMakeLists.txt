# Benchmarks: executables that print tables and write build/bench/*.json.
# Not tests: ctest does not run them.
flexmdo_executable(flexmdo_bench_dds flexmdo-bench-dds SOURCES bench_dds.cpp
  LINK flexmdo::echo_node flexmdo::test_support nlohmann_json::nlohmann_json)
target_compile_definitions(flexmdo_bench_dds PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}"
  FLEXMDO_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
add_dependencies(flexmdo_bench_dds flexmdo_echo)

flexmdo_executable(flexmdo_bench_loads flexmdo-bench-loads SOURCES bench_loads.cpp
  LINK flexmdo::loads_core flexmdo::loads_case nlohmann_json::nlohmann_json)
target_compile_definitions(flexmdo_bench_loads PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}"
  FLEXMDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

flexmdo_executable(flexmdo_bench_panels flexmdo-bench-panels SOURCES bench_panels.cpp
  LINK flexmdo::panel_core nlohmann_json::nlohmann_json)
target_compile_definitions(flexmdo_bench_panels PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}")

flexmdo_executable(flexmdo_bench_sections flexmdo-bench-sections SOURCES bench_sections.cpp
  LINK flexmdo::section_node flexmdo::loads_node flexmdo::test_support nlohmann_json::nlohmann_json)
target_compile_definitions(flexmdo_bench_sections PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}"
  FLEXMDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXMDO_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(flexmdo_bench_sections flexmdo_panel_sizer)

flexmdo_executable(flexmdo_bench_condensation flexmdo-bench-condensation SOURCES bench_condensation.cpp
  LINK flexmdo::condensation_core nlohmann_json::nlohmann_json)
target_compile_definitions(flexmdo_bench_condensation PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}")

flexmdo_executable(flexmdo_bench_study flexmdo-bench-study SOURCES bench_study.cpp
  LINK flexmdo::orchestrator_node flexmdo::test_support nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB)
target_compile_definitions(flexmdo_bench_study PRIVATE FLEXMDO_BENCH_DIR="${FLEXMDO_BENCH_DIR}"
  FLEXMDO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXMDO_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(flexmdo_bench_study flexmdo_orchestrator flexmdo_loads flexmdo_panel_sizer flexmdo_section_sizer
  flexmdo_condensation flexmdo_dashboard)
