# copvk_hitbench: `copvk hitbench`, a fixed set of generated timelines run by every method and
# measured, with tables shaped like the paper's.
find_package(nlohmann_json CONFIG REQUIRED)
copvk_app_library(hitbench SOURCES
  bench_set.cpp
  bench_report.cpp
  PUBLIC copvk::synth copvk::cop copvk::eval copvk::hit nlohmann_json::nlohmann_json)
