#pragma once
// The per-frame files of a rendered bundle (`copvk synth`, `copvk import-hot3d-sample`):
// images/NAME, masks/object/NAME, masks/left-hand/NAME and masks/right-hand/NAME, NAME the
// frame index as six digits .png.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "synth/frame_renderer.h"

namespace copvk::synth {

// hit.json's "camera" object.
nlohmann::json camera_json(const CameraModel& camera);

// Makes the four folders under `dir`.
void make_frame_folders(const std::filesystem::path& dir);

// Writes frame t's image and masks under `dir`; returns the members of its hit.json frame
// record that name them: "image", "object_mask", "occluder_masks".
nlohmann::json write_frame_files(const std::filesystem::path& dir, std::size_t t, int width,
                                 int height, const FrameImages& images);

}  // namespace copvk::synth
