# copvk_app_library(NAME SOURCES file... [PUBLIC dep...] [PRIVATE dep...])
# One of apps/' static libraries: copvk_NAME with the alias copvk::NAME, its headers included
# as "NAME/file.h" (the folder above the library's), the project's warnings.
function(copvk_app_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(copvk_${name} STATIC ${ARG_SOURCES})
  add_library(copvk::${name} ALIAS copvk_${name})
  target_include_directories(copvk_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(copvk_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_options(copvk_${name} PRIVATE -Wall -Wextra)
endfunction()
