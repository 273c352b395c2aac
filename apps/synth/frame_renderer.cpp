#include "synth/frame_renderer.h"

#include <algorithm>
#include <cmath>

#include "copvk/engine/error.h"

namespace copvk::synth {
namespace {

using Eigen::Vector3d;

const Vector3d kObjectColour(0.85, 0.72, 0.25), kHandColour(0.86, 0.62, 0.5);
const Vector3d kTableA(0.55, 0.42, 0.3), kTableB(0.48, 0.36, 0.26), kWall(0.7, 0.72, 0.75);
const Vector3d kLight = Vector3d(0.3, -0.5, -1).normalized();  // camera frame, from above-left

// Appends `vertices` (V x 3, their own frame) moved into the camera frame by T.
template <typename T>
void append_posed(std::vector<float>& out, const std::vector<T>& vertices, const Pose& T_cam) {
  for (std::size_t i = 0; i < vertices.size(); i += 3) {
    const Vector3d p = T_cam * Vector3d(vertices[i], vertices[i + 1], vertices[i + 2]);
    out.insert(out.end(), {float(p.x()), float(p.y()), float(p.z())});
  }
}

}  // namespace

CameraModel camera_model(const std::string& kind) {
  if (kind == "epic") return {854, 480, 460, 460, 426.5, 239.5};
  if (kind == "hot3d") return {1408, 1408, 610, 610, 703.5, 703.5};
  fail_input("synth: --camera \"" + kind + "\": expected epic or hot3d");
}

CameraModel scaled(const CameraModel& c, double scale) {
  if (!(scale > 0 && scale <= 1))
    fail_input("synth: --scale " + std::to_string(scale) + ": expected a fraction in (0, 1]");
  const int w = std::max(1, int(std::lround(c.width * scale)));
  const int h = std::max(1, int(std::lround(c.height * scale)));
  const double sx = double(w) / c.width, sy = double(h) / c.height;
  // Pixel edges scale; OpenCV's centres sit half a pixel inside them.
  return {w, h, c.fx * sx, c.fy * sy, (c.cx + 0.5) * sx - 0.5, (c.cy + 0.5) * sy - 0.5};
}

FrameRenderer::FrameRenderer(const Context& context, const CameraModel& camera,
                             const io::TriangleMesh& object, bool table)
    : camera_(camera),
      object_(object),
      table_(table),
      raster_(context, static_cast<std::uint32_t>(camera.width),
              static_cast<std::uint32_t>(camera.height)) {}

FrameImages FrameRenderer::render(const Pose& T_world_from_camera, const Pose& T_world_from_object,
                                  const std::array<HandMesh, 2>& hands,
                                  const std::array<Pose, 2>& T_world_from_hand) {
  const Pose T_camera_from_world = T_world_from_camera.inverse();
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces = object_.faces;
  append_posed(vertices, object_.vertices, T_camera_from_world * T_world_from_object);
  std::array<std::uint32_t, 3> first_face{0, 0, 0};  // object, left, right
  for (int s = 0; s < 2; ++s) {
    const auto base = static_cast<std::uint32_t>(vertices.size() / 3);
    first_face[s + 1] = static_cast<std::uint32_t>(faces.size() / 3);
    append_posed(vertices, hands[s].vertices, T_camera_from_world * T_world_from_hand[s]);
    for (std::uint32_t f : hands[s].faces) faces.push_back(base + f);
  }
  // The rasterizer samples pixel centres at +0.5; OpenCV puts them at integers.
  const Intrinsics K{float(camera_.fx), float(camera_.fy), float(camera_.cx + 0.5),
                     float(camera_.cy + 0.5)};
  const DepthImage image = raster_.render(vertices, faces, K);

  const std::size_t pixels = std::size_t(camera_.width) * camera_.height;
  FrameImages out;
  out.object_mask.assign(pixels, 0);
  out.hand_mask[0].assign(pixels, 0);
  out.hand_mask[1].assign(pixels, 0);
  out.rgb.assign(pixels * 3, 0.0f);
  const Vector3d eye = T_world_from_camera.translation();
  for (std::size_t i = 0; i < pixels; ++i) {
    const int x = int(i % camera_.width), y = int(i / camera_.width);
    Vector3d colour;
    const std::uint32_t f = image.face[i];
    if (f == DepthImage::kNoFace) {
      const Vector3d ray_c((x - camera_.cx) / camera_.fx, (y - camera_.cy) / camera_.fy, 1);
      const Vector3d ray = T_world_from_camera.linear() * ray_c;
      if (table_ && ray.z() < -1e-6) {
        const Vector3d hit = eye - ray * (eye.z() / ray.z());
        const bool dark = (int(std::floor(hit.x() / 0.05)) + int(std::floor(hit.y() / 0.05))) & 1;
        const double fog = std::exp(-0.25 * (hit - eye).norm());
        colour = (dark ? kTableB : kTableA) * fog + kWall * (1 - fog);
      } else {
        colour = kWall;
      }
    } else {
      const int owner = f < first_face[1] ? 0 : (f < first_face[2] ? 1 : 2);
      if (owner == 0)
        out.object_mask[i] = 1;
      else
        out.hand_mask[owner - 1][i] = 1;
      const float* a = &vertices[3 * faces[3 * f]];
      const float* b = &vertices[3 * faces[3 * f + 1]];
      const float* c = &vertices[3 * faces[3 * f + 2]];
      const Vector3d e1(b[0] - a[0], b[1] - a[1], b[2] - a[2]),
          e2(c[0] - a[0], c[1] - a[1], c[2] - a[2]);
      const Vector3d n = e1.cross(e2).normalized();
      const double lambert = std::abs(n.dot(kLight));
      colour = (owner == 0 ? kObjectColour : kHandColour) * (0.35 + 0.65 * lambert);
    }
    for (int k = 0; k < 3; ++k) out.rgb[3 * i + k] = float(colour[k]);
  }
  return out;
}

}  // namespace copvk::synth
