#pragma once
// Reads a WebXR hand (a skinned glTF 2.0 hand whose joints carry the 25 names of WebXR Hand
// Input, as the W3C input profiles' generic-hand left.glb and right.glb do) into the model that
// copvk/optim/hands/webxr_hand.h poses. Vertices that share a position (texture seams) are
// welded into one, so that the surface is closed and its normals smooth.
#include <filesystem>

#include "copvk/optim/hands/webxr_hand.h"

namespace copvk::io {

WebXrHandModel load_webxr_hand(const std::filesystem::path& path);

}  // namespace copvk::io
