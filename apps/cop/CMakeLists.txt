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
target_include_directories(copvk_cop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_cop PUBLIC copvk::optim copvk::engine Eigen3::Eigen)
target_compile_options(copvk_cop PRIVATE -Wall -Wextra)
