#include "synth/frame_files.h"

#include <cstdio>

#include "io/image_io.h"

namespace copvk::synth {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFolders[] = {"images", "masks/object", "masks/left-hand",
                                    "masks/right-hand"};

void write_mask(const fs::path& path, int w, int h, const std::vector<std::uint8_t>& mask) {
  io::write_gray_image(path, w, h, std::vector<float>(mask.begin(), mask.end()));
}

}  // namespace

nlohmann::json camera_json(const CameraModel& camera) {
  return {{"width", camera.width}, {"height", camera.height}, {"fx", camera.fx},
          {"fy", camera.fy},       {"cx", camera.cx},         {"cy", camera.cy}};
}

void make_frame_folders(const fs::path& dir) {
  for (const char* d : kFolders) fs::create_directories(dir / d);
}

nlohmann::json write_frame_files(const fs::path& dir, std::size_t t, int width, int height,
                                 const FrameImages& images) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.png", t);
  const std::string image = std::string("images/") + name,
                    object = std::string("masks/object/") + name,
                    left = std::string("masks/left-hand/") + name,
                    right = std::string("masks/right-hand/") + name;
  io::write_rgb_png(dir / image, width, height, images.rgb);
  write_mask(dir / object, width, height, images.object_mask);
  write_mask(dir / left, width, height, images.hand_mask[0]);
  write_mask(dir / right, width, height, images.hand_mask[1]);
  return {{"image", image}, {"object_mask", object}, {"occluder_masks", {left, right}}};
}

}  // namespace copvk::synth
