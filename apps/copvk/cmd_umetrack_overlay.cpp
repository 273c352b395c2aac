#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "commands.h"
#include "copvk/engine/context.h"
#include "copvk/engine/error.h"
#include "copvk/optim/hands/umetrack_hand.h"
#include "io/hot3d_io.h"
#include "io/image_io.h"
#include "io/umetrack_io.h"
#include "synth/frame_renderer.h"

namespace copvk::cli {
namespace {

namespace fs = std::filesystem;
using synth::Pose;

Pose pose_of(const std::array<double, 16>& m) {
  Pose p = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) p.matrix()(r, c) = m[4 * r + c];
  return p;
}

// Draws a 3-pixel-wide segment from a to b (pixel coordinates) into an RGB image.
void draw_line(std::vector<float>& rgb, int w, int h, Eigen::Vector2d a, Eigen::Vector2d b,
               const Eigen::Vector3d& colour) {
  const int steps = std::max(1, int((b - a).norm() * 2));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (double(i) / steps);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = int(std::floor(p.x())) + dx, y = int(std::floor(p.y())) + dy;
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        for (int k = 0; k < 3; ++k) rgb[3 * (std::size_t(y) * w + x) + k] = float(colour[k]);
      }
  }
}

struct OverlayArgs {
  std::string sequence, output, camera;
  int frame = -1;
  std::string device;
};

void run_overlay(const OverlayArgs& a) {
  const fs::path dir = a.sequence;
  const auto model = io::load_umetrack_model(dir / "umetrack_hand_user_profile.json");
  const auto hands = io::load_umetrack_trajectory(dir / "umetrack_hand_pose_trajectory.jsonl");
  const auto headset = io::load_hot3d_pose_csv(dir / "headset_trajectory.csv");
  if (!fs::exists(dir / "camera_models.json"))
    fail_input((dir / "camera_models.json").string() +
               " does not exist: umetrack-overlay reads Quest 3 recordings (camera_models.json)");
  const auto cameras = io::load_hot3d_camera_models(dir / "camera_models.json");
  if (hands.empty() || headset.empty() || cameras.empty())
    fail_input(a.sequence +
               ": the hand trajectory, the headset trajectory and the camera models "
               "must each have an entry");
  const std::size_t index = a.frame < 0 ? hands.size() / 2 : std::size_t(a.frame);
  if (index >= hands.size())
    fail_input("--frame " + std::to_string(a.frame) + ": the trajectory has " +
               std::to_string(hands.size()) + " frames");
  const auto& frame = hands[index];
  auto camera_it = std::find_if(cameras.begin(), cameras.end(), [&](const io::Hot3dCamera& c) {
    return a.camera.empty() || c.label == a.camera;
  });
  if (camera_it == cameras.end())
    fail_input("--camera " + a.camera + ": no camera with that label");
  const io::Hot3dCamera& cam = *camera_it;
  const auto device =
      std::min_element(headset.begin(), headset.end(), [&](const auto& p, const auto& q) {
        return std::llabs(p.timestamp_ns - frame.timestamp_ns) <
               std::llabs(q.timestamp_ns - frame.timestamp_ns);
      });
  if (std::llabs(device->timestamp_ns - frame.timestamp_ns) > 20'000'000)
    fail_input(a.sequence + ": no headset pose within 20 ms of hand frame " +
               std::to_string(index));
  const Pose T_world_from_camera =
      pose_of(device->T_world_from_local) * pose_of(cam.T_device_from_camera);

  std::array<HandMesh, 2> meshes;
  std::array<Pose, 2> identity = {Pose::Identity(), Pose::Identity()};
  for (const auto& [right, pose] : frame.hands) {
    HandMesh& m = meshes[right ? 1 : 0];
    m.vertices = pose_umetrack(model, pose.joint_angles, pose.T_world_from_wrist, right);
    m.faces = umetrack_triangles(model, right);
  }
  ContextOptions options;
  options.device = a.device;
  Context context(options);
  const synth::CameraModel pinhole{cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy};
  synth::FrameRenderer renderer(context, pinhole, io::TriangleMesh{}, false);
  synth::FrameImages images =
      renderer.render(T_world_from_camera, Pose::Identity(), meshes, identity);

  const Pose T_camera_from_world = T_world_from_camera.inverse();
  const auto project = [&](const Eigen::Vector3d& world) {
    const Eigen::Vector3d c = T_camera_from_world * world;
    return Eigen::Vector2d(cam.fx * c.x() / c.z() + cam.cx + 0.5,
                           cam.fy * c.y() / c.z() + cam.cy + 0.5);
  };
  std::cout << "frame " << index << " (t = " << frame.timestamp_ns << " ns), camera " << cam.label
            << " (" << cam.projection << " drawn as a pinhole)\n";
  for (const auto& [right, pose] : frame.hands) {
    const Pose W = pose_of(pose.T_world_from_wrist);
    const Eigen::Vector3d origin = W.translation();
    const Eigen::Vector3d in_camera = T_camera_from_world * origin;
    const Eigen::Vector3d axis_colours[3] = {{1, 0.1, 0.1}, {0.1, 0.9, 0.1}, {0.2, 0.3, 1}};
    if (in_camera.z() > 0.01)
      for (int k = 0; k < 3; ++k)
        draw_line(images.rgb, cam.width, cam.height, project(origin),
                  project(origin + 0.04 * W.linear().col(k)), axis_colours[k]);
    const std::size_t pixels =
        std::size_t(std::count(images.hand_mask[right].begin(), images.hand_mask[right].end(), 1));
    const Eigen::Vector2d px = project(origin);
    std::cout << (right ? "right" : "left") << " hand: wrist at pixel (" << px.x() << ", " << px.y()
              << "), " << in_camera.z() << " m in front; " << pixels << " visible hand pixels\n";
  }
  io::write_rgb_png(a.output, cam.width, cam.height, images.rgb);
  std::cout << "wrote " << a.output << "\n";
}

}  // namespace

void add_umetrack_overlay_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "umetrack-overlay",
      "Render a HOT3D Quest 3 recording's UmeTrack hands from a headset camera, wrist axes drawn");
  auto a = std::make_shared<OverlayArgs>();
  cmd->add_option(
         "SEQUENCE_DIR", a->sequence,
         "Recording directory (umetrack_hand_user_profile.json, "
         "umetrack_hand_pose_trajectory.jsonl, headset_trajectory.csv, camera_models.json)")
      ->required();
  cmd->add_option("-o,--output", a->output, "PNG to write")->required();
  cmd->add_option("--frame", a->frame, "Index into the hand trajectory (default: the middle)");
  cmd->add_option("--camera", a->camera, "Camera label (default: the first)");
  cmd->add_option("--device", a->device, "Vulkan device (see `copvk devices`)");
  cmd->callback([a] { run_overlay(*a); });
}

}  // namespace copvk::cli
