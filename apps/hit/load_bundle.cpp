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

std::array<double, 3> world_up_or_z(const Bundle& bundle) {
  return bundle.world_up.value_or(std::array<double, 3>{0, 0, 1});
}

Bundle BundleLoader::load() {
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

std::optional<fs::path> BundleLoader::named_file(const json& object, const std::string& key,
                                                 const std::string& path, bool required) {
  const auto name = f.string(object, key, path, required);
  if (!name) return std::nullopt;
  return existing(*name, path.empty() ? key : path + "." + key);
}

std::optional<fs::path> BundleLoader::existing(const std::string& name, const std::string& at) {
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

void BundleLoader::read_version(const json& doc) {
  const json* v = f.member(doc, "copvk_hit", "", true);
  if (!v) return;
  if (!v->is_number() || !std::isfinite(v->get<double>()) || v->get<double>() < 0) {
    f.problem("copvk_hit", "expected the format version, a number such as 1, got " + describe(*v));
    return;
  }
  const int major = static_cast<int>(std::floor(v->get<double>()));
  if (major != kFormatVersion)
    f.problem("copvk_hit", "format version " + v->dump() +
                               " is not supported; this copvk reads "
                               "version " +
                               std::to_string(kFormatVersion) + " (1.x)");
}

void BundleLoader::read_object(const json& doc) {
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
  if (const json* up = f.member(*object, "up", "object", false)) o.up = direction(*up, "object.up");
}

std::optional<std::array<double, 3>> BundleLoader::direction(const json& value,
                                                             const std::string& at) {
  const auto v = f.numbers(value, 3, at);
  if (!v) return std::nullopt;
  const double n = std::hypot((*v)[0], (*v)[1], (*v)[2]);
  if (!(n > 0 && std::isfinite(n))) {
    f.problem(at, "expected a non-zero direction [x, y, z]");
    return std::nullopt;
  }
  return std::array<double, 3>{(*v)[0] / n, (*v)[1] / n, (*v)[2] / n};
}

void BundleLoader::read_world(const json& doc) {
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

void BundleLoader::read_symmetry(const json& s) {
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

std::optional<Camera> BundleLoader::read_camera(const json& c, const std::string& path) {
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

Bundle load_bundle(const fs::path& path, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    fail_input(path.string() + ": does not exist (a HIT bundle is a directory holding hit.json)");
  const bool directory = fs::is_directory(path, ec);
  const fs::path json_file = directory ? path / "hit.json" : path;
  if (!fs::exists(json_file, ec))
    fail_input(json_file.string() +
               ": no such file (a HIT bundle is a directory holding hit.json)");
  return BundleLoader(directory ? path : path.parent_path(), json_file, options).load();
}

}  // namespace copvk::hit
