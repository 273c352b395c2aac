# copvk_hitbench: `copvk hitbench`, a fixed set of generated timelines run by every method and
# measured, with tables shaped like the paper's.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(copvk_hitbench STATIC
  bench_set.cpp
  bench_report.cpp)
add_library(copvk::hitbench ALIAS copvk_hitbench)
target_include_directories(copvk_hitbench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_hitbench PUBLIC copvk::synth copvk::cop copvk::eval copvk::hit
                      nlohmann_json::nlohmann_json)
target_compile_options(copvk_hitbench PRIVATE -Wall -Wextra)
