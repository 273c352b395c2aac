# Compiles every compute shader to SPIR-V at build time and embeds the words in the engine.
set(COPVK_SHADERS
  project_vertices
  face_setup
  bin_count
  bin_fill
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
)
set(COPVK_SHADER_TARGET_ENV vulkan1.2)

set(spv_files)
set(cpp_files)
set(registry_entries)
set(registry_declarations)
foreach(name IN LISTS COPVK_SHADERS)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.comp)
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/${name}.spv)
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/${name}.spv.cpp)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env ${COPVK_SHADER_TARGET_ENV}
            -I${CMAKE_CURRENT_SOURCE_DIR} --depfile ${spv}.d -o ${spv} ${src}
    DEPENDS ${src}
    DEPFILE ${spv}.d
    COMMENT "glslang: ${name}.comp"
    VERBATIM)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${spv} -DOUTPUT=${cpp} -DNAME=${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/spirv_to_cpp.cmake
    DEPENDS ${spv} ${PROJECT_SOURCE_DIR}/cmake/spirv_to_cpp.cmake
    VERBATIM)
  list(APPEND spv_files ${spv})
  list(APPEND cpp_files ${cpp})
  string(APPEND registry_declarations
    "extern const std::uint32_t ${name}[];\nextern const std::size_t ${name}_words;\n")
  string(APPEND registry_entries "    {\"${name}\", {${name}, ${name}_words}},\n")
endforeach()

configure_file(shader_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
add_library(copvk_shaders OBJECT ${cpp_files} ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp)
target_include_directories(copvk_shaders PRIVATE ${PROJECT_SOURCE_DIR}/engine/include)

set(COPVK_SPIRV_FILES ${spv_files} CACHE INTERNAL "SPIR-V modules built from shaders/")
set(COPVK_SHADER_TARGET_ENV ${COPVK_SHADER_TARGET_ENV} CACHE INTERNAL "")
