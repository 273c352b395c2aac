// COP on a timeline built in memory: a 6 x 4 x 2.5 cm box resting on a table, seen by three
// cameras whose masks are drawn by copvk's depth rasterizer. Prints how far from the truth COP
// found the box's centre (which its symmetries leave in place) and exits 0 within 5 mm.
#include <copvk/copvk.h>
#include <copvk/engine/depth_rasterizer.h>

#include <cmath>
#include <cstdio>

using namespace copvk;

int main() {
  const Context context;
  cop::Timeline timeline;
  timeline.name = "box";
  timeline.object.category = "box";
  timeline.object.is_instance = true;
  for (int i = 0; i < 8; ++i)  // corners; the box's frame has its base on z = 0
    for (double c : {(i & 1 ? 0.03 : -0.03), (i & 2 ? 0.02 : -0.02), (i & 4 ? 0.025 : 0.0)})
      timeline.object.vertices.push_back(float(c));
  timeline.object.faces = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                           2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  const Eigen::Isometry3d truth(Eigen::Translation3d(0.02, -0.01, 0) *
                                Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
  const cop::Camera camera{320, 240, 400, 400, 159.5, 119.5};
  DepthRasterizer rasterizer(context, 320, 240);
  std::vector<cop::FrameMasks> masks;
  for (int i = 0; i < 3; ++i) {
    const double a = 0.5 * i;  // cameras 40 cm away, 45 degrees up, around the box
    const Eigen::Vector3d eye = 0.4 * Eigen::Vector3d(std::cos(a), std::sin(a), 1).normalized();
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d z = -eye.normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    world_from_camera.linear() << x, z.cross(x), z;  // x right, y down, z at the origin
    world_from_camera.translation() = eye;
    cop::Matrix4 pose;
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose.data()) =
        world_from_camera.matrix();
    timeline.frames.push_back({i, pose, camera, true});
    std::vector<float> seen;  // the box's corners in the camera frame
    for (std::size_t v = 0; v < 24; v += 3)
      for (double c :
           Eigen::Vector3d(world_from_camera.inverse() * truth *
                           Eigen::Vector3f::Map(&timeline.object.vertices[v]).cast<double>()))
        seen.push_back(float(c));
    const DepthImage depth = rasterizer.render(seen, timeline.object.faces, {400, 400, 160, 120});
    cop::FrameMasks m;
    for (std::uint32_t face : depth.face) m.object.push_back(face != DepthImage::kNoFace);
    masks.push_back(m);
  }
  timeline.segments.push_back({cop::SegmentType::Static, 0, 2, std::nullopt, 0, 2});
  timeline.masks = [&](std::size_t i) { return masks[i]; };

  try {
    const cop::CopResult result = cop::run_cop(context, timeline, {});
    const cop::FramePose found = cop::complete_poses(timeline, cop::pose_samples(result)).front();
    const Eigen::Matrix4d world_from_object =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
            found.T_world_from_object.data());
    const Eigen::Vector4d centre(0, 0, 0.0125, 1);
    const double off = (world_from_object * centre - truth.matrix() * centre).norm();
    std::printf("box found %.1f mm from where it rests\n", 1000 * off);
    return off < 0.005 ? 0 : 1;
  } catch (const Error& e) {
    std::fprintf(stderr, "cop_in_memory: %s\n", e.what());
    return 2;
  }
}
