# libFuzzer targets, one per reader of untrusted input (scripts/fuzz.sh builds and runs them;
# docs/fuzzing.md).
add_library(copvk_fuzz_support STATIC fuzz_input.cpp seed_bundle.cpp)
target_link_libraries(copvk_fuzz_support PUBLIC copvk::hit copvk::engine)
set(COPVK_FUZZ_TARGETS obj gltf image npy hit_json topology priors poses timelines)
foreach(name ${COPVK_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE copvk_fuzz_support copvk::io copvk::hit
                        copvk::results copvk::cop)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM COPVK_FUZZ_TARGETS PREPEND fuzz_)
add_custom_target(fuzzers DEPENDS ${COPVK_FUZZ_TARGETS})
