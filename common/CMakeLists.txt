# Shared pieces: small utilities (no DDS) and the DDS layer.
add_library(flexmdo_util util/src/errors.cpp util/src/checksum.cpp util/src/matrix_market.cpp util/src/hull.cpp
  util/src/memory.cpp util/src/thread_pool.cpp)
add_library(flexmdo::util ALIAS flexmdo_util)
target_include_directories(flexmdo_util PUBLIC util/include)
target_link_libraries(flexmdo_util PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(flexmdo_util PRIVATE ${FLEXMDO_WARNINGS})
# One version for every executable and status sample: the CMake project's.
target_compile_definitions(flexmdo_util PUBLIC FLEXMDO_VERSION="${PROJECT_VERSION}")

# Strict YAML reading (case and panels files): only the readers of files
# link it, never a physics core.
add_library(flexmdo_yaml util/src/yaml_reader.cpp)
add_library(flexmdo::yaml ALIAS flexmdo_yaml)
target_link_libraries(flexmdo_yaml PUBLIC flexmdo::util yaml-cpp)
target_compile_options(flexmdo_yaml PRIVATE ${FLEXMDO_WARNINGS})

add_subdirectory(domain)
add_subdirectory(translate)
add_subdirectory(dds)
