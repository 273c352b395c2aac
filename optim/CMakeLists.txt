find_package(Eigen3 REQUIRED NO_MODULE)
find_package(meshoptimizer REQUIRED)
add_library(copvk_optim STATIC
  src/geometry/kabsch.cpp
  src/geometry/mesh_distance.cpp
  src/geometry/mesh_normals.cpp
  src/geometry/mesh_simplification.cpp
  src/geometry/mesh_symmetry.cpp
  src/geometry/resting_poses.cpp
  src/geometry/roi_crop.cpp
  src/hands/copvk_hand.cpp
  src/hands/copvk_hand_digits.cpp
  src/hands/copvk_hand_geometry.cpp
  src/hands/mano_hand.cpp
  src/hands/palm_frame.cpp
  src/hands/skinned_contact_regions.cpp
  src/hands/umetrack_hand.cpp
  src/hands/webxr_hand.cpp
  src/metrics/contact_metrics.cpp
  src/metrics/pose_metrics.cpp
  src/pose/pose_gradients.cpp
  src/pose/pose_parameters.cpp
  src/pose/rotation_6d.cpp
  src/solver/adam.cpp
  src/solver/grasp_priors.cpp
  src/solver/segment_energies.cpp
  src/solver/segment_solver.cpp
  src/solver/temporal_smoothness.cpp)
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
