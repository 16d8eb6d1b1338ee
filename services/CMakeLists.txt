add_subdirectory(echo)
add_subdirectory(loads)
add_subdirectory(panel-sizer)
add_subdirectory(section-sizer)
