# flexmdo-dashboard (issue 17): the live study in the browser. The view
# (samples -> page parts and events; no DDS, no HTTP), the page (web/,
# embedded in the executable: nothing is fetched at run time) and the
# service (DDS readers, cpp-httplib with server-sent events).
add_library(flexmdo_dashboard_view view/view.cpp)
add_library(flexmdo::dashboard_view ALIAS flexmdo_dashboard_view)
target_include_directories(flexmdo_dashboard_view PUBLIC view)
target_link_libraries(flexmdo_dashboard_view PUBLIC flexmdo::watch nlohmann_json::nlohmann_json)
target_compile_options(flexmdo_dashboard_view PRIVATE ${FLEXMDO_WARNINGS})

# web/index.html as a C++ string (a raw literal; the page must not contain its delimiter).
set(page ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html)
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/index_html.cpp)
add_custom_command(OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${page} -DOUTPUT=${page_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${page} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the dashboard page")

# Debian's libcpp-httplib-dev: the header and its compiled part (libcpp-httplib.so).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
flexmdo_executable(flexmdo_dashboard flexmdo-dashboard INSTALL SOURCES main.cpp ${page_cpp}
  LINK flexmdo::dashboard_view flexmdo::loads_node flexmdo::watch flexmdo::dds CLI11::CLI11 nlohmann_json::nlohmann_json
  PkgConfig::CPP_HTTPLIB Threads::Threads)

flexmdo_test_program(dashboard_view_test SOURCES view/view_test.cpp LINK flexmdo::dashboard_view)
flexmdo_add_test(NAME dashboard_view AREA dashboard KIND unit TIMEOUT 60 COMMAND $<TARGET_FILE:dashboard_view_test>)
