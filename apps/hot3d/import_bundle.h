#pragma once
// `copvk import-hot3d-sample`: a HIT bundle (docs/format.md) of a HOT3D Quest 3 recording, with
// masks rendered from the real object and hand poses (docs/hot3d_sample.md).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "copvk/engine/context.h"
#include "hit/bundle.h"

namespace copvk::hot3d {

struct ImportOptions {
  std::filesystem::path sequence, output;
  std::filesystem::path objects;  // HOT3D's NAME.obj meshes and models_info.json
  std::string object;             // name or uid; empty: the one the hands touch in most frames
  std::string camera;             // camera label; empty: the first of camera_models.json
  double scale = 1;               // image resolution factor, (0, 1]
};

struct ObjectContacts {
  std::string uid, name;
  std::size_t contact_frames = 0;    // frames where a hand touches it
  std::size_t contact_vertices = 0;  // in-contact hand vertices over all frames and hands
};

struct ImportReport {
  std::vector<ObjectContacts> objects;    // the recording's objects that have a mesh
  std::vector<std::string> without_mesh;  // uids of those that do not
  std::string object_uid, object_name;
  bool object_named = false;  // chosen by ImportOptions::object rather than by contact
  std::string camera, projection;
  int width = 0, height = 0;
  std::vector<std::size_t> object_pixels;                      // per frame
  std::map<std::string, std::vector<std::size_t>> in_contact;  // per side, per frame
  std::vector<hit::Segment> segments;
};

// Writes the bundle to options.output (staged, renamed into place when complete). `step` is
// called before each frame is rendered. Throws copvk::Error (InvalidInput) on bad input.
ImportReport import_hot3d_sample(const Context& context, const ImportOptions& options,
                                 const std::function<void()>& step);

}  // namespace copvk::hot3d
