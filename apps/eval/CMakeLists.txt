# copvk_eval: the metrics of docs/method.md ("Metrics") of a run against its bundle (`copvk eval`).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(eval SOURCES
  eval_object.cpp
  frame_ious.cpp
  ground_truth_pose.cpp
  run_metrics.cpp
  metric_summary.cpp
  eval_report.cpp
  PUBLIC copvk::engine copvk::optim copvk::hit copvk::results nlohmann_json::nlohmann_json
         Eigen3::Eigen)
