find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
add_executable(copvk
  main.cpp
  interrupt.cpp
  number_lists.cpp
  bench_views.cpp
  cmd_devices.cpp
  cmd_render.cpp
  cmd_bench.cpp
  bench_geometry.cpp
  cmd_validate.cpp
  cmd_timelines.cpp)
target_link_libraries(copvk PRIVATE copvk::engine copvk::optim copvk::io copvk::hit CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(copvk PRIVATE
  COPVK_SAMPLE_MESH="${PROJECT_SOURCE_DIR}/assets/sample_mug.obj")
target_compile_options(copvk PRIVATE -Wall -Wextra)
install(TARGETS copvk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
