add_library(copvk_engine STATIC
  src/vulkan_functions.cpp
  src/device_selection.cpp
  src/context.cpp
  src/buffer.cpp
  src/shader_interface.cpp
  src/compute_pipeline.cpp
  src/command_stream.cpp
  src/silhouette_renderer.cpp
  src/silhouette_stages.cpp
  src/render_checks.cpp
  src/tile_layout.cpp
  src/mesh_topology.cpp
  src/geometry_energies.cpp
  src/culling_bounds.cpp
  src/depth_rasterizer.cpp
  $<TARGET_OBJECTS:copvk_shaders>
)
add_library(copvk::engine ALIAS copvk_engine)
target_include_directories(copvk_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(copvk_engine PUBLIC VK_NO_PROTOTYPES)
target_link_libraries(copvk_engine PUBLIC Vulkan::Headers PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_options(copvk_engine PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
set_target_properties(copvk_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME copvk_engine)

install(TARGETS copvk_engine EXPORT copvkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/copvk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT copvkTargets NAMESPACE copvk:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/copvk)
