#include "hit/bundle_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include "copvk/engine/error.h"
#include "hit/hand_topology.h"
#include "io/image_io.h"
#include "io/input_file.h"
#include "io/npy.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

namespace fs = std::filesystem;
using nlohmann::json;

void BundleLoader::read_frames(const json& doc, bool camera_ok) {
  const json* frames = f.member(doc, "frames", "", true);
  if (!frames) return;
  if (!frames->is_array() || frames->empty()) {
    f.problem("frames", "expected a non-empty array of frames, got " + describe(*frames));
    return;
  }
  std::optional<std::int64_t> previous;
  for (std::size_t i = 0; i < frames->size(); ++i) {
    if (options_.poll) options_.poll();
    const std::string at = index_path("frames", i);
    const json& e = (*frames)[i];
    Frame fr;
    if (!e.is_object()) {
      f.problem(at, "expected an object, got " + describe(e));
      bundle.frames.push_back(fr);
      mask_known.push_back(false);
      continue;
    }
    f.unknown_members(
        e, at, {"frame", "image", "object_mask", "occluder_masks", "T_world_from_camera", "camera"},
        bundle.warnings);
    if (auto n = f.integer(e, "frame", at)) {
      fr.number = *n;
      if (previous && *n <= *previous)
        f.problem(at + ".frame", "expected frame numbers to increase strictly; " +
                                     std::to_string(*n) + " follows " + std::to_string(*previous));
      previous = *n;
    }
    fr.image = named_file(e, "image", at, false);
    const auto mask = named_file(e, "object_mask", at, true);
    if (mask) fr.object_mask = *mask;
    if (const json* occ = f.member(e, "occluder_masks", at, false)) {
      if (!occ->is_array())
        f.problem(at + ".occluder_masks", "expected an array of file names, got " + describe(*occ));
      else
        for (std::size_t j = 0; j < occ->size(); ++j) {
          const std::string oat = index_path(at + ".occluder_masks", j);
          if (!(*occ)[j].is_string())
            f.problem(oat, "expected a file name, got " + describe((*occ)[j]));
          else if (auto file = existing((*occ)[j].get<std::string>(), oat))
            fr.occluder_masks.push_back(*file);
        }
    }
    if (const json* T = f.member(e, "T_world_from_camera", at, false))
      fr.T_world_from_camera = f.rigid(*T, at + ".T_world_from_camera");
    fr.camera = bundle.camera;
    bool frame_camera_ok = camera_ok;
    if (const json* c = f.member(e, "camera", at, false)) {
      const auto cam = read_camera(*c, at + ".camera");
      if (cam)
        fr.camera = *cam;
      else
        frame_camera_ok = false;
    }
    mask_known.push_back(frame_camera_ok && mask && check_masks(fr, at));
    bundle.frames.push_back(std::move(fr));
  }
}

bool BundleLoader::check_masks(Frame& fr, const std::string& at) {
  const auto check = [&](const fs::path& file,
                         const std::string& where) -> std::optional<io::Image> {
    try {
      return io::read_image(file, io::ImageSize{fr.camera.width, fr.camera.height});
    } catch (const Error& e) {
      f.problem(where, e.what());
      return std::nullopt;
    }
  };
  const auto object = check(fr.object_mask, at + ".object_mask");
  if (object) {
    const std::vector<std::uint8_t> pixels = io::mask_pixels(*object);
    fr.object_visible = std::find(pixels.begin(), pixels.end(), 1) != pixels.end();
  }
  for (std::size_t j = 0; j < fr.occluder_masks.size(); ++j)
    check(fr.occluder_masks[j], index_path(at + ".occluder_masks", j));
  // The frame's picture, which only the overlays read: checked here, not after the
  // optimisation.
  if (fr.image) check(*fr.image, at + ".image");
  return object.has_value();
}

std::optional<io::NpyArray> BundleLoader::frame_array(const fs::path& file, const std::string& at,
                                                      std::vector<std::size_t> trailing,
                                                      const std::string& expected) {
  try {
    io::NpyArray a = io::read_npy(file);
    std::vector<std::size_t> shape = {frame_count()};
    bool ok = a.shape.size() == trailing.size() + 1 && a.shape[0] == frame_count();
    for (std::size_t d = 0; ok && d < trailing.size(); ++d)
      ok = trailing[d] == 0 ? a.shape[d + 1] > 0 : a.shape[d + 1] == trailing[d];
    if (!ok) {
      problems.add(file, "",
                   "shape " + a.shape_text() + "; expected " + expected +
                       " with F = " + std::to_string(frame_count()) + " frames (named by " + at +
                       " in " + f.file().filename().string() + ")");
      return std::nullopt;
    }
    return a;
  } catch (const Error& e) {
    f.problem(at, e.what());
    return std::nullopt;
  }
}

std::optional<std::vector<std::optional<Matrix4>>> BundleLoader::transforms(const io::NpyArray& a,
                                                                            const fs::path& file) {
  std::vector<std::optional<Matrix4>> out(frame_count());
  bool ok = true;
  for (std::size_t t = 0; t < frame_count(); ++t) {
    Matrix4 m;
    std::copy_n(a.values.begin() + 16 * t, 16, m.begin());
    bool all_nan = true;
    for (double x : m) all_nan = all_nan && std::isnan(x);
    if (all_nan) continue;
    if (const auto why = rigid_problem(m)) {
      problems.add(file, "[" + std::to_string(t) + "]",
                   "frame " + std::to_string(bundle.frames[t].number) +
                       ": expected a rigid transform or all NaN (none): " + *why);
      ok = false;
      continue;
    }
    out[t] = m;
  }
  if (!ok) return std::nullopt;
  return out;
}

void BundleLoader::read_hands(const json& doc) {
  const json* hands = f.member(doc, "hands", "", false);
  if (!hands) return;
  if (!hands->is_object()) {
    f.problem("hands",
              "expected an object with \"left\" and/or \"right\", got " + describe(*hands));
    return;
  }
  for (const auto& [side, h] : hands->items()) {
    const std::string at = "hands." + side;
    if (side != "left" && side != "right") {
      f.problem(at, "expected the side \"left\" or \"right\"");
      continue;
    }
    if (!h.is_object()) {
      f.problem(
          at, "expected {\"topology\", \"vertices\", \"T_camera_from_hand\"}, got " + describe(h));
      continue;
    }
    f.unknown_members(h, at, {"topology", "vertices", "T_camera_from_hand"}, bundle.warnings);
    const auto topo_file = named_file(h, "topology", at, true);
    const auto vert_file = named_file(h, "vertices", at, true);
    const auto tf_file = named_file(h, "T_camera_from_hand", at, true);
    std::optional<HandTopology> topology;
    if (topo_file) topology = read_hand_topology(*topo_file, *topo_file, problems);
    std::optional<io::NpyArray> vertices, T;
    if (vert_file) vertices = frame_array(*vert_file, at + ".vertices", {0, 3}, "(F, V, 3)");
    if (tf_file) T = frame_array(*tf_file, at + ".T_camera_from_hand", {4, 4}, "(F, 4, 4)");
    if (!topology || !vertices || !T) continue;
    HandTrack track;
    track.topology = std::move(*topology);
    track.vertex_count = vertices->shape[1];
    if (track.vertex_count > io::kMaxMeshVertices) {
      problems.add(*vert_file, "",
                   "holds hands of " + std::to_string(track.vertex_count) + " vertices; at most " +
                       std::to_string(io::kMaxMeshVertices) + " are read");
      continue;
    }
    if (largest_index(track.topology) >= static_cast<long long>(track.vertex_count)) {
      problems.add(*topo_file, "",
                   "uses vertex index " + std::to_string(largest_index(track.topology)) +
                       "; the hand has " + std::to_string(track.vertex_count) + " vertices (" +
                       vert_file->filename().string() + ")");
      continue;
    }
    auto poses = transforms(*T, *tf_file);
    if (!poses) continue;
    const std::size_t per_frame = track.vertex_count * 3;
    bool finite = true;
    for (std::size_t t = 0; t < frame_count() && finite; ++t) {
      if (!(*poses)[t]) continue;  // no detection: the vertices may be anything
      for (std::size_t i = 0; i < per_frame; ++i)
        if (!std::isfinite(vertices->values[t * per_frame + i])) {
          problems.add(*vert_file, "[" + std::to_string(t) + "]",
                       "frame " + std::to_string(bundle.frames[t].number) +
                           " has a detected hand (T_camera_from_hand is set) but non-finite "
                           "vertices");
          finite = false;
          break;
        }
    }
    if (!finite) continue;
    track.T_camera_from_hand = std::move(*poses);
    track.vertices.assign(vertices->values.begin(), vertices->values.end());
    bundle.hands[side] = std::move(track);
  }
}

std::optional<std::size_t> BundleLoader::frame_index(std::int64_t number) const {
  std::size_t lo = 0, hi = bundle.frames.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (bundle.frames[mid].number < number)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo < bundle.frames.size() && bundle.frames[lo].number == number) return lo;
  return std::nullopt;
}

}  // namespace copvk::hit
