find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
# The MANO contact regions, embedded so the installed tool needs no data files.
set(mano_regions ${PROJECT_SOURCE_DIR}/assets/mano_contact_regions.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${mano_regions})
file(READ ${mano_regions} MANO_REGIONS_JSON)
configure_file(mano_regions.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/mano_regions.cpp @ONLY)
add_executable(copvk
  ${CMAKE_CURRENT_BINARY_DIR}/mano_regions.cpp
  cmd_mano_topology.cpp
  main.cpp
  interrupt.cpp
  number_lists.cpp
  bench_views.cpp
  cmd_devices.cpp
  cmd_render.cpp
  cmd_bench.cpp
  bench_geometry.cpp
  bundle_options.cpp
  cmd_validate.cpp
  cmd_timelines.cpp
  cmd_synth.cpp
  hand_model_option.cpp
  cmd_umetrack_overlay.cpp
  cmd_grasps.cpp
  cmd_import_hot3d_sample.cpp
  cmd_eval.cpp
  cmd_run.cpp
  run_bundle.cpp
  cmd_batch.cpp
  batch_outputs.cpp
  cmd_report.cpp
  solver_options.cpp
  cmd_priors.cpp
  cmd_hitbench.cpp
  shipped_data.cpp)
target_link_libraries(copvk PRIVATE copvk::engine copvk::optim copvk::io copvk::hit copvk::synth copvk::hot3d copvk::eval copvk::cop copvk::outputs copvk::hitbench copvk::batch copvk::report CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(copvk PRIVATE COPVK_VERSION="${PROJECT_VERSION}")
target_include_directories(copvk PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(copvk PRIVATE -Wall -Wextra)
install(TARGETS copvk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The files the tool ships (shipped_data.h), beside it in the build tree as once installed.
set(shipped_priors ${PROJECT_SOURCE_DIR}/assets/priors/epic_synth_priors.json)
set(shipped_mesh ${PROJECT_SOURCE_DIR}/assets/sample_mug.obj)
configure_file(${shipped_priors} ${CMAKE_CURRENT_BINARY_DIR}/../share/copvk/priors/epic_synth_priors.json
               COPYONLY)
configure_file(${shipped_mesh} ${CMAKE_CURRENT_BINARY_DIR}/../share/copvk/sample_mug.obj COPYONLY)
install(FILES ${shipped_priors} DESTINATION ${CMAKE_INSTALL_DATADIR}/copvk/priors)
install(FILES ${shipped_mesh} DESTINATION ${CMAKE_INSTALL_DATADIR}/copvk)
