find_package(Catch2 REQUIRED)
include(Catch)

add_library(copvk_reference STATIC
  reference/soft_silhouette_reference.cpp
  reference/geometry_reference.cpp
  reference/depth_raster_reference.cpp)
target_include_directories(copvk_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(copvk_reference PUBLIC copvk::engine)

# The heaviest under the sanitizers first, so that the sanitizer pass's ctest -j starts them early.
set(copvk_test_files
  test_cop_run.cpp
  test_cop_choices.cpp
  test_mask_fit.cpp
  test_eval.cpp
  test_synth.cpp
  test_grasps.cpp
  test_hit_bundle.cpp
  test_hit_bundle_errors.cpp
  test_batch.cpp
  test_segment_solver.cpp
  test_silhouette_forward.cpp
  test_silhouette_backward.cpp
  test_dense_mesh.cpp
  test_embedding.cpp
  test_errors.cpp
  test_tile_layout.cpp
  test_io.cpp
  test_obj.cpp
  test_gltf.cpp
  test_io_data.cpp
  test_npy.cpp
  test_timelines.cpp
  test_roi_crop.cpp
  test_results.cpp
  test_umetrack.cpp
  test_webxr_hand.cpp
  test_mano.cpp
  test_geometry.cpp
  test_pose_gradients.cpp
  test_segment_energies.cpp
  test_copvk_hand.cpp
  test_copvk_hand_surface.cpp
  test_depth_raster.cpp
  test_mesh_distance.cpp
  test_contact_metrics.cpp
  test_pose_metrics.cpp
  test_grasp_priors.cpp
  test_temporal_smoothness.cpp
  test_mesh_symmetry.cpp
  test_mesh_simplification.cpp
  test_resting_poses.cpp
  test_palm_frame.cpp
  test_timeline.cpp
  test_shader_interface.cpp)
add_executable(copvk_tests
  test_main.cpp
  support/test_context.cpp
  support/scenes.cpp
  support/hit_fixture.cpp
  support/mesh_intersection.cpp
  support/copvk_hand_fixture.cpp
  ${copvk_test_files})
# Not a unity build: test files keep small helpers with generic names (generated, random_pose)
# that in one translation unit would overload each other silently; one did, and a COP test
# generated its bundle with the eval tests' helper.
set_target_properties(copvk_tests PROPERTIES UNITY_BUILD OFF)
# engine/src for unit tests of internal pieces (tile_layout.h).
target_include_directories(copvk_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${PROJECT_SOURCE_DIR}/engine/src)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(copvk_tests PRIVATE copvk_reference copvk::engine copvk::optim copvk::io copvk::hit copvk::results copvk::synth copvk::eval copvk::hot3d copvk::cop copvk::outputs copvk::hitbench copvk::batch Catch2::Catch2
                      nlohmann_json::nlohmann_json ZLIB::ZLIB)

# Every test runs with the Khronos validation layer; any message fails it (test_main.cpp).
set(test_environment "COPVK_VALIDATION=1")
if(COPVK_SANITIZE)
  # The sanitizer pass (scripts/test.sh): one ctest per test file, not per case, since loading
  # the test binary's 260 shared libraries under AddressSanitizer takes 0.7 s a process. Cases
  # tagged [not-sanitized] only generate more of what other cases already run under the
  # sanitizers and are left to the Release pass, which registers every case, as are the
  # command-line scripts; so the filter below leaves nothing unrun. `~[.]` keeps out Catch's
  # hidden cases, as the Release pass does ([.mano] needs the user's own MANO model). A file
  # with a [data] case reports "skipped" (77) where ../shared/data is absent, its other cases run.
  foreach(file ${copvk_test_files})
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME ${stem}
      COMMAND copvk_tests --filenames-as-tags "[#${stem}]~[not-sanitized]~[.]" --warn NoTests
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${stem} PROPERTIES ENVIRONMENT "${test_environment}" LABELS sanitize
                                            SKIP_RETURN_CODE 77)
  endforeach()
else()
  # --warn NoTests: a test whose name ctest mangles (a ';' splits it) matches nothing and must fail,
  # not pass having run nothing.
  catch_discover_tests(copvk_tests
    TEST_SPEC "~[data]~[.mano]"  # [.mano] needs the user's own MANO model
    EXTRA_ARGS --warn NoTests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "${test_environment}" LABELS engine)
  catch_discover_tests(copvk_tests
    TEST_SPEC "[data]"
    TEST_PREFIX "data: "
    EXTRA_ARGS --warn NoTests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "${test_environment}" LABELS data SKIP_RETURN_CODE 77)

  find_program(SPIRV_VAL spirv-val REQUIRED)
  add_test(NAME spirv_val
    COMMAND ${CMAKE_COMMAND} -DSPIRV_VAL=${SPIRV_VAL} -DTARGET_ENV=${COPVK_SHADER_TARGET_ENV}
            "-DMODULES=${COPVK_SPIRV_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/run_spirv_val.cmake)
  set_tests_properties(spirv_val PROPERTIES LABELS engine)

  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:copvk>
                            ${PROJECT_SOURCE_DIR}/assets/sample_mug.obj)
  set_tests_properties(cli PROPERTIES LABELS engine ENVIRONMENT "${test_environment}")

  add_test(NAME cli_batch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_batch.sh $<TARGET_FILE:copvk>)
  set_tests_properties(cli_batch PROPERTIES LABELS engine ENVIRONMENT "${test_environment}")

  add_test(NAME slurm_batch
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm.sh $<TARGET_FILE:copvk> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm_batch PROPERTIES LABELS slurm ENVIRONMENT "${test_environment}"
                       SKIP_RETURN_CODE 77)

  add_test(NAME report_chromium
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report.sh $<TARGET_FILE:copvk>)
  set_tests_properties(report_chromium PROPERTIES LABELS engine ENVIRONMENT "${test_environment}"
                       SKIP_RETURN_CODE 77)

  add_test(NAME deploy_manifests
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_deploy.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(deploy_manifests PROPERTIES LABELS engine)

  add_test(NAME find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package -P ${PROJECT_SOURCE_DIR}/cmake/test_package.cmake)
  set_tests_properties(find_package PROPERTIES LABELS engine ENVIRONMENT "${test_environment}")

  add_test(NAME cli_data COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_data.sh $<TARGET_FILE:copvk>
                                 ${PROJECT_SOURCE_DIR}/../shared/data)
  set_tests_properties(cli_data PROPERTIES LABELS data ENVIRONMENT "${test_environment}" SKIP_RETURN_CODE 77)
endif()
