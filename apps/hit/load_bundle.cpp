#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "copvk/engine/error.h"
#include "hit/bundle.h"
#include "hit/hand_topology.h"
#include "hit/json_fields.h"
#include "io/image_io.h"
#include "io/input_file.h"
#include "io/npy.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

namespace fs = std::filesystem;
using nlohmann::json;

std::array<double, 3> world_up_or_z(const Bundle& bundle) {
  return bundle.world_up.value_or(std::array<double, 3>{0, 0, 1});
}

namespace {

constexpr int kFormatVersion = 1;

class Loader {
 public:
  Loader(const fs::path& directory, const fs::path& json_file, const LoadOptions& options)
      : f(problems, json_file), json_file_(json_file), options_(options) {
    bundle.directory = directory;
    bundle.json_file = json_file;
  }

  Bundle load() {
    const json doc = read_json_file(json_file_, "bundle's hit.json");
    if (!doc.is_object())
      fail_input(json_file_.string() + ": expected a JSON object, got " + describe(doc));
    read_version(doc);
    problems.throw_if_any("invalid HIT bundle " + bundle.directory.string());
    f.unknown_members(doc, "",
                      {"copvk_hit", "name", "object", "camera", "hands", "frames", "segments",
                       "ground_truth", "world"},
                      bundle.warnings);
    if (auto name = f.string(doc, "name", "")) bundle.name = *name;
    read_object(doc);
    if (const json* camera = f.member(doc, "camera", "", true))
      if (auto c = read_camera(*camera, "camera")) bundle.camera = *c;
    const bool camera_ok = problems.empty();
    read_frames(doc, camera_ok);
    read_hands(doc);
    read_segments(doc);
    read_ground_truth(doc);
    read_world(doc);
    problems.throw_if_any("invalid HIT bundle " + bundle.directory.string());
    return std::move(bundle);
  }

 private:
  Problems problems;
  JsonFields f;
  fs::path json_file_;
  LoadOptions options_;
  Bundle bundle;
  std::vector<bool> mask_known;  // per frame: whether its object mask was read

  std::size_t frame_count() const { return bundle.frames.size(); }

  // The file a string member names, relative to the bundle; a problem when it does not exist.
  std::optional<fs::path> named_file(const json& object, const std::string& key,
                                     const std::string& path, bool required) {
    const auto name = f.string(object, key, path, required);
    if (!name) return std::nullopt;
    return existing(*name, path.empty() ? key : path + "." + key);
  }

  std::optional<fs::path> existing(const std::string& name, const std::string& at) {
    if (options_.poll) options_.poll();
    if (name.empty()) {
      f.problem(at, "expected a file name, got an empty string");
      return std::nullopt;
    }
    const fs::path file = bundle.directory / name;
    std::error_code ec;
    if (!options_.allow_outside_paths && !io::resolves_inside(file, bundle.directory)) {
      f.problem(at, "names " + name +
                        ", which resolves outside the bundle (expected a path inside it; "
                        "--allow-outside-paths allows others)");
      return std::nullopt;
    }
    if (!fs::is_regular_file(file, ec)) {
      f.problem(at, "names " + file.string() + ", which does not exist");
      return std::nullopt;
    }
    bundle.files.push_back(file);
    return file;
  }

  void read_version(const json& doc) {
    const json* v = f.member(doc, "copvk_hit", "", true);
    if (!v) return;
    if (!v->is_number() || !std::isfinite(v->get<double>()) || v->get<double>() < 0) {
      f.problem("copvk_hit",
                "expected the format version, a number such as 1, got " + describe(*v));
      return;
    }
    const int major = static_cast<int>(std::floor(v->get<double>()));
    if (major != kFormatVersion)
      f.problem("copvk_hit", "format version " + v->dump() +
                                 " is not supported; this copvk reads "
                                 "version " +
                                 std::to_string(kFormatVersion) + " (1.x)");
  }

  void read_object(const json& doc) {
    const json* object = f.member(doc, "object", "", true);
    if (!object) return;
    if (!object->is_object()) {
      f.problem("object", "expected an object, got " + describe(*object));
      return;
    }
    f.unknown_members(*object, "object",
                      {"mesh", "category", "mesh_units", "diameter", "symmetry", "up"},
                      bundle.warnings);
    ObjectInfo& o = bundle.object;
    if (auto mesh = named_file(*object, "mesh", "object", true)) {
      o.mesh = *mesh;
      try {
        const io::TriangleMesh m = io::load_mesh(*mesh, &bundle.warnings);
        if (m.face_count() == 0) f.problem("object.mesh", mesh->string() + " has no triangles");
      } catch (const Error& e) {
        f.problem("object.mesh", e.what());
      }
    }
    if (auto category = f.string(*object, "category", "object")) o.category = *category;
    if (auto units = f.string(*object, "mesh_units", "object")) {
      o.units = *units;
      if (*units == "m")
        o.metres_per_unit = 1;
      else if (*units == "cm")
        o.metres_per_unit = 0.01;
      else if (*units == "mm")
        o.metres_per_unit = 0.001;
      else
        f.problem("object.mesh_units", "expected \"m\", \"cm\" or \"mm\", got \"" + *units + "\"");
    }
    if (auto diameter = f.number(*object, "diameter", "object", false)) {
      if (*diameter > 0)
        o.diameter = *diameter;
      else
        f.problem("object.diameter",
                  "expected a diameter > 0 in mesh units, got " + std::to_string(*diameter));
    }
    if (const json* symmetry = f.member(*object, "symmetry", "object", false))
      read_symmetry(*symmetry);
    if (const json* up = f.member(*object, "up", "object", false))
      o.up = direction(*up, "object.up");
  }

  // A non-zero 3-vector, normalised.
  std::optional<std::array<double, 3>> direction(const json& value, const std::string& at) {
    const auto v = f.numbers(value, 3, at);
    if (!v) return std::nullopt;
    const double n = std::hypot((*v)[0], (*v)[1], (*v)[2]);
    if (!(n > 0 && std::isfinite(n))) {
      f.problem(at, "expected a non-zero direction [x, y, z]");
      return std::nullopt;
    }
    return std::array<double, 3>{(*v)[0] / n, (*v)[1] / n, (*v)[2] / n};
  }

  void read_world(const json& doc) {
    const json* world = f.member(doc, "world", "", false);
    if (world) {
      if (!world->is_object()) {
        f.problem("world", "expected an object, got " + describe(*world));
        return;
      }
      f.unknown_members(*world, "world", {"up"}, bundle.warnings);
      if (const json* up = f.member(*world, "up", "world", false))
        bundle.world_up = direction(*up, "world.up");
    }
    const bool has_static =
        std::any_of(bundle.segments.begin(), bundle.segments.end(),
                    [](const Segment& s) { return s.type == SegmentType::Static; });
    if (!bundle.world_up && has_static)
      bundle.warnings.push_back(json_file_.string() +
                                ": world.up is not declared; static segments assume the world's "
                                "+z axis points up");
  }

  void read_symmetry(const json& s) {
    if (!s.is_object()) {
      f.problem("object.symmetry", "expected an object, got " + describe(s));
      return;
    }
    f.unknown_members(s, "object.symmetry", {"symmetries_discrete", "symmetries_continuous"},
                      bundle.warnings);
    if (const json* d = f.member(s, "symmetries_discrete", "object.symmetry", false)) {
      const std::string base = "object.symmetry.symmetries_discrete";
      if (!d->is_array())
        f.problem(base, "expected an array of 4x4 transforms, got " + describe(*d));
      else
        for (std::size_t i = 0; i < d->size(); ++i) {
          // BOP stores translations in the model's units: rigid, but not necessarily small.
          if (auto m = f.rigid((*d)[i], index_path(base, i)))
            bundle.object.symmetry.discrete.push_back(*m);
        }
    }
    if (const json* c = f.member(s, "symmetries_continuous", "object.symmetry", false)) {
      const std::string base = "object.symmetry.symmetries_continuous";
      if (!c->is_array()) {
        f.problem(base, "expected an array of {\"axis\", \"offset\"}, got " + describe(*c));
        return;
      }
      for (std::size_t i = 0; i < c->size(); ++i) {
        const std::string at = index_path(base, i);
        const json& e = (*c)[i];
        if (!e.is_object()) {
          f.problem(at, "expected {\"axis\": [3], \"offset\": [3]}, got " + describe(e));
          continue;
        }
        Symmetry::Continuous sym;
        const json* axis = f.member(e, "axis", at, true);
        const auto a = axis ? f.numbers(*axis, 3, at + ".axis") : std::nullopt;
        if (a && std::hypot((*a)[0], (*a)[1], (*a)[2]) == 0) {
          f.problem(at + ".axis", "expected a non-zero axis");
          continue;
        }
        const json* offset = f.member(e, "offset", at, false);
        const auto o = offset ? f.numbers(*offset, 3, at + ".offset")
                              : std::optional<std::vector<double>>(std::vector<double>(3, 0.0));
        if (!a || !o) continue;
        std::copy(a->begin(), a->end(), sym.axis.begin());
        std::copy(o->begin(), o->end(), sym.offset.begin());
        bundle.object.symmetry.continuous.push_back(sym);
      }
    }
  }

  std::optional<Camera> read_camera(const json& c, const std::string& path) {
    if (!c.is_object()) {
      f.problem(path, "expected {\"width\", \"height\", \"fx\", \"fy\", \"cx\", \"cy\"}, got " +
                          describe(c));
      return std::nullopt;
    }
    f.unknown_members(c, path, {"width", "height", "fx", "fy", "cx", "cy"}, bundle.warnings);
    const std::size_t before = problems.size();
    Camera cam;
    const auto w = f.integer(c, "width", path), h = f.integer(c, "height", path);
    const auto fx = f.number(c, "fx", path), fy = f.number(c, "fy", path);
    const auto cx = f.number(c, "cx", path), cy = f.number(c, "cy", path);
    if (w && (*w <= 0 || *w > 65536))
      f.problem(path + ".width", "expected 1 to 65536 pixels, got " + std::to_string(*w));
    if (h && (*h <= 0 || *h > 65536))
      f.problem(path + ".height", "expected 1 to 65536 pixels, got " + std::to_string(*h));
    // As the renderer's floats: 1e-300 would become 0 there, 1e300 infinity.
    const auto focal_ok = [](double v) {
      return v >= std::numeric_limits<float>::min() && v <= std::numeric_limits<float>::max();
    };
    const auto text = [](double v) {
      char out[32];
      std::snprintf(out, sizeof out, "%g", v);
      return std::string(out);
    };
    if (fx && !focal_ok(*fx))
      f.problem(path + ".fx",
                "expected a focal length > 0 pixels within a float's range, got " + text(*fx));
    if (fy && !focal_ok(*fy))
      f.problem(path + ".fy",
                "expected a focal length > 0 pixels within a float's range, got " + text(*fy));
    if (problems.size() != before) return std::nullopt;
    cam.width = int(*w);
    cam.height = int(*h);
    cam.fx = *fx;
    cam.fy = *fy;
    cam.cx = *cx;
    cam.cy = *cy;
    return cam;
  }

  void read_frames(const json& doc, bool camera_ok) {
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
          e, at,
          {"frame", "image", "object_mask", "occluder_masks", "T_world_from_camera", "camera"},
          bundle.warnings);
      if (auto n = f.integer(e, "frame", at)) {
        fr.number = *n;
        if (previous && *n <= *previous)
          f.problem(at + ".frame", "expected frame numbers to increase strictly; " +
                                       std::to_string(*n) + " follows " +
                                       std::to_string(*previous));
        previous = *n;
      }
      fr.image = named_file(e, "image", at, false);
      const auto mask = named_file(e, "object_mask", at, true);
      if (mask) fr.object_mask = *mask;
      if (const json* occ = f.member(e, "occluder_masks", at, false)) {
        if (!occ->is_array())
          f.problem(at + ".occluder_masks",
                    "expected an array of file names, got " + describe(*occ));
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

  // Mask sizes against the frame's camera; whether the object is visible. True when the
  // object mask could be read and has the right size.
  bool check_masks(Frame& fr, const std::string& at) {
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

  // An (F, ...) array of the bundle's frames; nullopt and a problem when its shape differs.
  std::optional<io::NpyArray> frame_array(const fs::path& file, const std::string& at,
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

  // Per frame: nullopt for an all-NaN matrix (no detection / unknown), else a rigid transform.
  std::optional<std::vector<std::optional<Matrix4>>> transforms(const io::NpyArray& a,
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

  void read_hands(const json& doc) {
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
        f.problem(at, "expected {\"topology\", \"vertices\", \"T_camera_from_hand\"}, got " +
                          describe(h));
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
                     "holds hands of " + std::to_string(track.vertex_count) +
                         " vertices; at most " + std::to_string(io::kMaxMeshVertices) +
                         " are read");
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

  std::optional<std::size_t> frame_index(std::int64_t number) const {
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

  void read_segments(const json& doc) {
    const json* segments = f.member(doc, "segments", "", true);
    if (!segments) return;
    if (!segments->is_array() || segments->empty()) {
      f.problem("segments", "expected a non-empty array of segments, got " + describe(*segments));
      return;
    }
    bool any_static = false;
    for (std::size_t i = 0; i < segments->size(); ++i) {
      const std::string at = index_path("segments", i);
      const json& e = (*segments)[i];
      if (!e.is_object()) {
        f.problem(at, "expected {\"type\", \"first\", \"last\", \"hand\"}, got " + describe(e));
        continue;
      }
      f.unknown_members(e, at, {"type", "first", "last", "hand"}, bundle.warnings);
      Segment s;
      const std::size_t before = problems.size();
      if (auto type = f.string(e, "type", at)) {
        if (*type == "static")
          s.type = SegmentType::Static;
        else if (*type == "unstable")
          s.type = SegmentType::Unstable;
        else if (*type == "stable")
          s.type = SegmentType::Stable;
        else
          f.problem(at + ".type",
                    "expected \"static\", \"unstable\" or \"stable\", got \"" + *type + "\"");
      }
      const auto first = f.integer(e, "first", at), last = f.integer(e, "last", at);
      if (first && last && *first > *last)
        f.problem(at,
                  "first " + std::to_string(*first) + " is after last " + std::to_string(*last));
      for (auto [value, key] : {std::pair{first, "first"}, std::pair{last, "last"}})
        if (value && !frame_index(*value))
          f.problem(at + "." + key, "frame " + std::to_string(*value) + " is not in frames");
      const json* hand = f.member(e, "hand", at, false);
      if (hand && !hand->is_null()) {
        if (!hand->is_string() || (*hand != "left" && *hand != "right"))
          f.problem(at + ".hand", "expected \"left\", \"right\" or null, got " + describe(*hand));
        else
          s.hand = hand->get<std::string>();
      }
      if (problems.size() != before) continue;
      s.first = *first;
      s.last = *last;
      s.first_index = *frame_index(*first);
      s.last_index = *frame_index(*last);
      if (s.type == SegmentType::Static && s.hand)
        f.problem(at + ".hand", "a static segment has no hand; expected null");
      if (s.type != SegmentType::Static) {
        if (!s.hand)
          f.problem(at + ".hand", std::string("a ") + segment_type_name(s.type) +
                                      " segment needs its hand, \"left\" or \"right\"");
        else if (!bundle.hands.count(*s.hand) && !hands_named_but_broken(doc, *s.hand))
          f.problem(at + ".hand", "names the " + *s.hand + " hand, which hands does not have");
      }
      if (!bundle.segments.empty()) {
        const Segment& p = bundle.segments.back();
        if (s.first < p.last)
          f.problem(at, "starts at frame " + std::to_string(s.first) +
                            ", before the previous segment ends (" + std::to_string(p.last) +
                            "); segments are ordered and may share only a boundary frame");
        else if (s.first > p.last && s.first_index > p.last_index + 1)
          bundle.warnings.push_back(f.file().string() + ": " + at + ": frames " +
                                    std::to_string(bundle.frames[p.last_index + 1].number) + "-" +
                                    std::to_string(bundle.frames[s.first_index - 1].number) +
                                    " belong to no segment");
      }
      any_static = any_static || s.type == SegmentType::Static;
      check_segment_frames(s, at);
      bundle.segments.push_back(s);
    }
    if (any_static) {
      std::vector<std::int64_t> missing;
      for (const Frame& fr : bundle.frames)
        if (!fr.T_world_from_camera) missing.push_back(fr.number);
      if (!missing.empty())
        f.problem("frames",
                  "the timeline has static segments, so every frame needs "
                  "T_world_from_camera; " +
                      std::to_string(missing.size()) + " lack it, first frame " +
                      std::to_string(missing.front()));
    }
  }

  // Hands that failed to load were reported already; do not report them again as missing.
  static bool hands_named_but_broken(const json& doc, const std::string& side) {
    const auto h = doc.find("hands");
    return h != doc.end() && h->is_object() && h->contains(side);
  }

  // A segment needs something to fit: a frame with the object visible (and, for hand
  // segments, the hand detected).
  void check_segment_frames(const Segment& s, const std::string& at) {
    const HandTrack* hand =
        s.hand && bundle.hands.count(*s.hand) ? &bundle.hands.at(*s.hand) : nullptr;
    if (s.type != SegmentType::Static && !hand) return;  // reported elsewhere
    for (std::size_t i = s.first_index; i <= s.last_index; ++i)
      if (!mask_known[i]) return;  // that mask's problem is reported already
    for (std::size_t i = s.first_index; i <= s.last_index; ++i)
      if (bundle.frames[i].object_visible && (!hand || hand->T_camera_from_hand[i])) return;
    f.problem(at, std::string("no frame of this ") + segment_type_name(s.type) + " segment has " +
                      (hand ? "both a non-empty object mask and a detected " + *s.hand + " hand"
                            : std::string("a non-empty object mask")));
  }

  void read_ground_truth(const json& doc) {
    const json* gt = f.member(doc, "ground_truth", "", false);
    if (!gt) return;
    if (!gt->is_object()) {
      f.problem("ground_truth", "expected an object, got " + describe(*gt));
      return;
    }
    f.unknown_members(*gt, "ground_truth",
                      {"T_world_from_object", "T_world_from_camera", "object_mesh", "hands"},
                      bundle.warnings);
    GroundTruth g;
    const auto read_poses = [&](const std::string& key, std::vector<std::optional<Matrix4>>& to) {
      if (auto file = named_file(*gt, key, "ground_truth", false))
        if (auto a = frame_array(*file, "ground_truth." + key, {4, 4}, "(F, 4, 4)"))
          if (auto poses = transforms(*a, *file)) to = std::move(*poses);
    };
    read_poses("T_world_from_object", g.T_world_from_object);
    read_poses("T_world_from_camera", g.T_world_from_camera);
    if (const json* hands = f.member(*gt, "hands", "ground_truth", false))
      read_ground_truth_hands(*hands, g);
    if (auto mesh = named_file(*gt, "object_mesh", "ground_truth", false)) {
      try {
        io::load_mesh(*mesh, &bundle.warnings);
        g.object_mesh = *mesh;
      } catch (const Error& e) {
        f.problem("ground_truth.object_mesh", e.what());
      }
    }
    bundle.ground_truth = std::move(g);
  }

  void read_ground_truth_hands(const json& hands, GroundTruth& g) {
    if (!hands.is_object()) {
      f.problem("ground_truth.hands",
                "expected {\"left\": ..., \"right\": ...}, got " + describe(hands));
      return;
    }
    for (const auto& [side, h] : hands.items()) {
      const std::string at = "ground_truth.hands." + side;
      if (side != "left" && side != "right") {
        f.problem(at, "expected the side \"left\" or \"right\"");
        continue;
      }
      if (!h.is_object()) {
        f.problem(at, "expected {\"vertices\", \"contacts\"}, got " + describe(h));
        continue;
      }
      f.unknown_members(h, at, {"vertices", "contacts"}, bundle.warnings);
      const auto vert_file = named_file(h, "vertices", at, true);
      if (!vert_file) continue;
      const auto vertices = frame_array(*vert_file, at + ".vertices", {0, 3}, "(F, V, 3)");
      if (!vertices) continue;
      GroundTruthHand hand;
      hand.vertex_count = vertices->shape[1];
      const auto track = bundle.hands.find(side);
      if (track != bundle.hands.end() && track->second.vertex_count != hand.vertex_count) {
        problems.add(*vert_file, "",
                     "has " + std::to_string(hand.vertex_count) + " vertices per frame; hands." +
                         side + " has " + std::to_string(track->second.vertex_count));
        continue;
      }
      bool finite = true;
      for (double v : vertices->values) finite = finite && std::isfinite(v);
      if (!finite) {
        problems.add(*vert_file, "", "expected finite ground-truth hand vertices");
        continue;
      }
      hand.vertices.assign(vertices->values.begin(), vertices->values.end());
      if (auto file = named_file(h, "contacts", at, false)) {
        auto contacts = read_contacts(*file, hand.vertex_count);
        if (!contacts) continue;
        hand.contacts = std::move(*contacts);
      }
      g.hands[side] = std::move(hand);
    }
  }

  // {"threshold_m": 0.01, "frames": [[vertex indices], ...]}, one list per frame.
  std::optional<std::vector<std::vector<std::uint32_t>>> read_contacts(const fs::path& file,
                                                                       std::size_t vertex_count) {
    json doc;
    try {
      doc = read_json_file(file, "contact file");
    } catch (const Error& e) {
      problems.add(file, "", e.what());
      return std::nullopt;
    }
    const json* frames = doc.is_object() && doc.contains("frames") ? &doc["frames"] : nullptr;
    if (!frames || !frames->is_array() || frames->size() != frame_count()) {
      problems.add(file, "frames",
                   "expected an array of " + std::to_string(frame_count()) +
                       " lists of hand vertex indices, one per frame");
      return std::nullopt;
    }
    std::vector<std::vector<std::uint32_t>> out;
    for (std::size_t t = 0; t < frames->size(); ++t) {
      const json& list = (*frames)[t];
      std::vector<std::uint32_t> indices;
      bool ok = list.is_array();
      for (std::size_t i = 0; ok && i < list.size(); ++i) {
        ok = list[i].is_number_unsigned() && list[i].get<std::uint64_t>() < vertex_count;
        if (ok) indices.push_back(list[i].get<std::uint32_t>());
      }
      if (!ok) {
        problems.add(file, index_path("frames", t),
                     "expected a list of vertex indices below " + std::to_string(vertex_count));
        return std::nullopt;
      }
      out.push_back(std::move(indices));
    }
    return out;
  }
};

}  // namespace

Bundle load_bundle(const fs::path& path, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    fail_input(path.string() + ": does not exist (a HIT bundle is a directory holding hit.json)");
  const bool directory = fs::is_directory(path, ec);
  const fs::path json_file = directory ? path / "hit.json" : path;
  if (!fs::exists(json_file, ec))
    fail_input(json_file.string() +
               ": no such file (a HIT bundle is a directory holding hit.json)");
  return Loader(directory ? path : path.parent_path(), json_file, options).load();
}

}  // namespace copvk::hit
