# flexmdo_idl_library(<target> IDL <files...>): runs fastddsgen at build time
# into the build tree (generated code is never in git) and builds a library.
include_guard(GLOBAL)

function(flexmdo_idl_library target)
  cmake_parse_arguments(ARG "" "" "IDL" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  set(all_idl)
  foreach(idl ${ARG_IDL})
    list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  endforeach()
  foreach(idl ${ARG_IDL})
    get_filename_component(stem ${idl} NAME_WE)
    set(gen ${out_dir}/${stem}.cxx ${out_dir}/${stem}.h
            ${out_dir}/${stem}PubSubTypes.cxx ${out_dir}/${stem}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${gen}
      COMMAND ${FLEXMDO_FASTDDSGEN} -replace -cs -I ${CMAKE_CURRENT_SOURCE_DIR}
              -d ${out_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
      DEPENDS ${all_idl}
      COMMENT "fastddsgen ${idl}"
      VERBATIM)
    list(APPEND sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx)
  endforeach()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  # Generated code is not ours to warn about.
  target_compile_options(${target} PRIVATE -w)
endfunction()
