#include "hit/timeline.h"

#include <memory>

#include "hit/object_mesh.h"
#include "io/image_io.h"

namespace copvk::hit {
namespace {

struct MaskFiles {
  std::filesystem::path object;
  std::vector<std::filesystem::path> occluders;
  io::ImageSize size;
};

cop::FrameMasks read_masks(const MaskFiles& files) {
  cop::FrameMasks out;
  out.object = io::mask_pixels(io::read_image(files.object, files.size));
  for (const auto& file : files.occluders) {
    const std::vector<std::uint8_t> m = io::mask_pixels(io::read_image(file, files.size));
    if (out.occluder.empty()) out.occluder.assign(m.size(), 0);
    for (std::size_t p = 0; p < m.size(); ++p) out.occluder[p] |= m[p];
  }
  return out;
}

MaskFiles mask_files(const Frame& frame) {
  return {frame.object_mask, frame.occluder_masks, {frame.camera.width, frame.camera.height}};
}

}  // namespace

cop::FrameMasks read_frame_masks(const Bundle& bundle, std::size_t i) {
  return read_masks(mask_files(bundle.frames.at(i)));
}

std::optional<cop::FrameCrop> frame_crop(const Bundle& bundle, std::size_t i, int size) {
  return cop::crop_frame(read_frame_masks(bundle, i), bundle.frames.at(i).camera, size);
}

cop::Timeline timeline(const Bundle& b) {
  cop::Timeline t;
  t.name = b.name;
  io::TriangleMesh mesh = object_mesh_metres(b);
  t.object.category = b.object.category;
  t.object.vertices = std::move(mesh.vertices);
  t.object.faces = std::move(mesh.faces);
  t.object.up = b.object.up;
  t.object.is_instance = b.ground_truth && !b.ground_truth->object_mesh;
  t.hands = b.hands;
  auto files = std::make_shared<std::vector<MaskFiles>>();
  for (const Frame& f : b.frames) {
    t.frames.push_back({f.number, f.T_world_from_camera, f.camera, f.object_visible});
    files->push_back(mask_files(f));
  }
  t.segments = b.segments;
  t.world_up = b.world_up;
  t.masks = [files](std::size_t i) { return read_masks(files->at(i)); };
  return t;
}

}  // namespace copvk::hit
