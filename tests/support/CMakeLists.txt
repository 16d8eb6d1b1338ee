add_library(flexmdo_test_support process.cpp)
add_library(flexmdo::test_support ALIAS flexmdo_test_support)
target_include_directories(flexmdo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexmdo_test_support PUBLIC Threads::Threads)
