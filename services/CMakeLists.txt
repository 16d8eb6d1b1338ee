add_subdirectory(echo)
