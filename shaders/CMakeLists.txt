# Compiles every compute shader to SPIR-V at build time and embeds the words in the engine.
set(COPVK_SHADERS
  project_vertices
  face_setup
  bin_count
  bin_fill
  bin_sort_step
  bin_order
  scan_reduce
  scan_blocks
  scan_apply
  raster_forward
  mask_loss_reduce
  raster_backward
  raster_fused
  tile_classify
  dispatch_args
  face_gradients
  vertex_gradients
  pose_object
  push_energy
  pull_nearest
  pull_energy
  depth_raster
)
set(COPVK_SORT_SIZES 8 16 32 64 128)
set(COPVK_SHADER_TARGET_ENV vulkan1.2)

set(spv_files)
set(cpp_files)
set(registry_entries)
set(registry_declarations)

# Compiles SOURCE.comp with the given -D definitions into the embedded module NAME.
function(copvk_add_shader name source)
  cmake_parse_arguments(ARG "" "" "DEFINES;DEPENDS" ${ARGN})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${source}.comp)
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/${name}.spv)
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/${name}.spv.cpp)
  set(defines)
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defines -D${d})
  endforeach()
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env ${COPVK_SHADER_TARGET_ENV} ${defines}
            -I${CMAKE_CURRENT_SOURCE_DIR} -I${CMAKE_CURRENT_BINARY_DIR}
            --depfile ${spv}.d -o ${spv} ${src}
    DEPENDS ${src} ${ARG_DEPENDS}
    DEPFILE ${spv}.d
    COMMENT "glslang: ${name}"
    VERBATIM)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${spv} -DOUTPUT=${cpp} -DNAME=${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/spirv_to_cpp.cmake
    DEPENDS ${spv} ${PROJECT_SOURCE_DIR}/cmake/spirv_to_cpp.cmake
    VERBATIM)
  set(spv_files ${spv_files} ${spv} PARENT_SCOPE)
  set(cpp_files ${cpp_files} ${cpp} PARENT_SCOPE)
  set(registry_declarations "${registry_declarations}extern const std::uint32_t ${name}[];\nextern const std::size_t ${name}_words;\n" PARENT_SCOPE)
  set(registry_entries "${registry_entries}    {\"${name}\", {${name}, ${name}_words}},\n" PARENT_SCOPE)
endfunction()

foreach(name IN LISTS COPVK_SHADERS)
  copvk_add_shader(${name} ${name})
endforeach()

# E_SG sorts T values per (contact, object vertex) pair with a network of SORT_N >= T inputs;
# one module per size.
foreach(n IN LISTS COPVK_SORT_SIZES)
  set(network ${CMAKE_CURRENT_BINARY_DIR}/sorting_network_${n}.glsl)
  add_custom_command(
    OUTPUT ${network}
    COMMAND ${CMAKE_COMMAND} -DN=${n} -DOUTPUT=${network}
            -P ${PROJECT_SOURCE_DIR}/cmake/sorting_network.cmake
    DEPENDS ${PROJECT_SOURCE_DIR}/cmake/sorting_network.cmake
    VERBATIM)
  copvk_add_shader(contact_consistency_${n} contact_consistency
                   DEFINES SORT_N_VARIANT=${n} DEPENDS ${network})
endforeach()

configure_file(shader_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
add_library(copvk_shaders OBJECT ${cpp_files} ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp)
target_include_directories(copvk_shaders PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)

set(COPVK_SPIRV_FILES ${spv_files} CACHE INTERNAL "SPIR-V modules built from shaders/")
set(COPVK_SHADER_TARGET_ENV ${COPVK_SHADER_TARGET_ENV} CACHE INTERNAL "")
