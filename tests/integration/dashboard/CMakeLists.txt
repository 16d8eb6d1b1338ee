# flexmdo-dashboard in headless Chromium (python3-selenium): services, a study
# over DDS, the page's numbers against the load set; screenshots in
# build/tests/dashboard/. Debian's python3 (the one python3-selenium is for).
flexmdo_add_test(NAME dashboard_browser AREA dashboard KIND integration LABELS security TIMEOUT 420
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.py ${PROJECT_BINARY_DIR}/tests/dashboard)
