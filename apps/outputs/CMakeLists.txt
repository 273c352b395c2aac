# copvk_outputs: what `copvk run` writes from a COP result (docs/format.md, "Outputs of a run"):
# segment reports, overlays, the glTF scene.
add_library(copvk_outputs STATIC run_outputs.cpp)
add_library(copvk::outputs ALIAS copvk_outputs)
target_include_directories(copvk_outputs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(copvk_outputs PUBLIC copvk::cop copvk::hit copvk::results copvk::eval)
target_compile_options(copvk_outputs PRIVATE -Wall -Wextra)
