# copvk_outputs: what `copvk run` writes from a COP result (docs/format.md, "Outputs of a run"):
# segment reports, overlays, the glTF scene.
copvk_app_library(outputs SOURCES run_outputs.cpp
  PUBLIC copvk::cop copvk::hit copvk::results copvk::eval)
