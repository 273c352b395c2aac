# copvk_eval: the metrics of docs/method.md ("Metrics") of a run against its bundle (`copvk eval`).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_eval STATIC
  eval_object.cpp
  frame_ious.cpp
  ground_truth_pose.cpp
  run_metrics.cpp
  metric_summary.cpp
  eval_report.cpp)
add_library(copvk::eval ALIAS copvk_eval)
target_include_directories(copvk_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_eval PUBLIC copvk::engine copvk::optim copvk::hit copvk::results
                      nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_options(copvk_eval PRIVATE -Wall -Wextra)
