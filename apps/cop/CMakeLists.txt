# copvk_cop: COP along a timeline, in memory (cop/timeline.h in, cop/cop_run.h out): segment
# inputs, initialisations, the visiting order with propagation, every frame's pose. It reads
# no file; hit/ converts bundles into its input.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(copvk_cop STATIC
  timeline.cpp
  rigid.cpp
  frame_crop.cpp
  frame_poses.cpp
  grasp_prior_sets.cpp
  segment_input.cpp
  initialisations.cpp
  mask_fit.cpp
  unseen_hand_frames.cpp
  tracked_start.cpp
  cop_run.cpp)
add_library(copvk::cop ALIAS copvk_cop)
# include/: the installed API (copvk/copvk.h, copvk/cop/). The folder above: the in-tree
# helpers the other apps share (cop/frame_crop.h, cop/eigen_pose.h, ...), not installed.
target_include_directories(copvk_cop PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(copvk_cop PUBLIC copvk::optim copvk::engine Eigen3::Eigen)
target_compile_options(copvk_cop PRIVATE -Wall -Wextra)
set_target_properties(copvk_cop PROPERTIES EXPORT_NAME cop OUTPUT_NAME copvk_cop)
install(TARGETS copvk_cop EXPORT copvkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/copvk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
