#include "hand_model_option.h"

#include <filesystem>

#include "copvk/engine/error.h"
#include "io/umetrack_io.h"
#include "io/webxr_hand_io.h"

namespace copvk::cli {

synth::HandModel load_hand_model(const std::string& file) {
  if (file.empty()) return {};
  const std::string ext = std::filesystem::path(file).extension().string();
  if (ext == ".json") return io::load_umetrack_model(file);
  if (ext == ".glb" || ext == ".gltf") return io::load_webxr_hand(file);
  fail_input("--hand-model \"" + file +
             "\": expected a UmeTrack model (.json) or a WebXR hand (.glb, .gltf)");
}

}  // namespace copvk::cli
