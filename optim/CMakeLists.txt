find_package(Eigen3 REQUIRED NO_MODULE)
find_package(meshoptimizer REQUIRED)
add_library(copvk_optim STATIC
  src/mesh_normals.cpp
  src/rotation_6d.cpp
  src/pose_gradients.cpp
  src/segment_energies.cpp
  src/roi_crop.cpp
  src/umetrack_hand.cpp
  src/mano_hand.cpp
  src/copvk_hand.cpp
  src/copvk_hand_geometry.cpp
  src/mesh_distance.cpp
  src/kabsch.cpp
  src/contact_metrics.cpp
  src/pose_metrics.cpp
  src/grasp_priors.cpp
  src/adam.cpp
  src/pose_parameters.cpp
  src/segment_solver.cpp
  src/temporal_smoothness.cpp
  src/mesh_symmetry.cpp
  src/mesh_simplification.cpp
  src/palm_frame.cpp
  src/resting_poses.cpp)
add_library(copvk::optim ALIAS copvk_optim)
target_include_directories(copvk_optim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(copvk_optim PUBLIC copvk::engine Eigen3::Eigen
  PRIVATE meshoptimizer::meshoptimizer)
target_compile_options(copvk_optim PRIVATE -Wall -Wextra)
set_target_properties(copvk_optim PROPERTIES EXPORT_NAME optim OUTPUT_NAME copvk_optim)
install(TARGETS copvk_optim EXPORT copvkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/copvk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
