#pragma once
// --hand-model of `copvk synth` and `copvk hitbench`: the hand to generate timelines with.
#include <string>

#include "synth/hand_rig.h"

namespace copvk::cli {

inline constexpr const char* kHandModelHelp =
    "A hand model to generate with instead of copvk's hand: UmeTrack's (generic_hand_model.json, "
    "or a HOT3D umetrack_hand_user_profile.json) or a WebXR hand (a skinned .glb or .gltf such "
    "as the WebXR generic hand's right.glb; the other side is its mirror image)";

// A UmeTrack model for a .json file, a WebXR hand for .glb or .gltf, copvk's hand for "".
synth::HandModel load_hand_model(const std::string& file);

}  // namespace copvk::cli
