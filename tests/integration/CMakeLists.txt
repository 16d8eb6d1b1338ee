add_subdirectory(dds)
add_subdirectory(loads)
add_subdirectory(panel)
add_subdirectory(section)
