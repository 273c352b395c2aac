#include "outputs/run_outputs.h"

#include <map>
#include <optional>

#include "cop/eigen_pose.h"
#include "copvk/engine/depth_rasterizer.h"
#include "eval/eval_object.h"
#include "eval/ground_truth_pose.h"
#include "hit/object_mesh.h"
#include "io/image_io.h"
#include "results/overlay.h"
#include "results/scene_glb.h"

namespace copvk::outputs {
namespace {

constexpr double kFramesPerSecond = 30;

std::vector<std::uint32_t> flat_faces(const hit::HandTopology& t) {
  std::vector<std::uint32_t> out;
  for (const auto& f : t.faces) out.insert(out.end(), f.begin(), f.end());
  return out;
}

std::map<std::int64_t, std::size_t> frame_indices(const hit::Bundle& b) {
  std::map<std::int64_t, std::size_t> out;
  for (std::size_t i = 0; i < b.frames.size(); ++i) out[b.frames[i].number] = i;
  return out;
}

}  // namespace

std::vector<results::SegmentReport> segment_reports(const hit::Bundle& b, const cop::CopResult& r) {
  std::vector<results::SegmentReport> out;
  std::optional<eval::EvalObject> truth_object;
  if (b.ground_truth && !b.ground_truth->T_world_from_object.empty())
    truth_object = eval::eval_object(b);
  for (std::size_t si = 0; si < r.segments.size(); ++si) {
    const hit::Segment& seg = b.segments[si];
    const cop::SolvedSegment& s = r.segments[si];
    results::SegmentReport rep;
    rep.type = hit::segment_type_name(seg.type);
    rep.first = seg.first;
    rep.last = seg.last;
    rep.hand = seg.hand;
    for (std::size_t i : s.input.frames) rep.frames_used.push_back(b.frames[i].number);
    for (const SolvedStart& st : s.starts) {
      std::string source = st.source;
      if (st.diverged)
        source += " (diverged after " + std::to_string(st.steps) + " steps)";
      else if (st.dropped)
        source += " (dropped after " + std::to_string(st.steps) + " steps)";
      std::optional<double> add;
      if (truth_object) {
        std::vector<Eigen::Isometry3d> camera_from_object;
        for (std::size_t t = 0; t < st.poses.size(); ++t)
          camera_from_object.push_back(s.input.camera_from_frame[t] * st.poses[t]);
        add = eval::mean_add_m(b, *truth_object, s.input.frames, camera_from_object, st.scale);
      }
      rep.initialisations.push_back({source, st.mask, st.stable_grasp, st.push, st.pull,
                                     st.smoothness, st.hand_prior, st.total, st.iou, add,
                                     st.energy_trace});
    }
    rep.chosen = s.chosen;
    for (const Eigen::Isometry3d& d : s.starts[s.chosen].hand_corrections)
      rep.hand_corrections.push_back(cop::matrix4(d));
    rep.reason = s.reason;
    out.push_back(rep);
  }
  return out;
}

void write_overlays(const Context& context, const hit::Bundle& b,
                    const std::vector<cop::FramePose>& poses,
                    const std::filesystem::path& directory, const std::function<void()>& poll) {
  const io::TriangleMesh object_mesh = hit::object_mesh_metres(b);
  const std::vector<float>& object = object_mesh.vertices;
  const std::vector<std::uint32_t>& object_faces = object_mesh.faces;
  const auto index = frame_indices(b);
  std::map<std::pair<int, int>, std::unique_ptr<DepthRasterizer>> rasterizers;
  std::map<std::string, std::vector<std::uint32_t>> hand_faces;
  for (const auto& [side, hand] : b.hands) hand_faces[side] = flat_faces(hand.topology);
  for (const cop::FramePose& p : poses) {
    if (poll) poll();
    const std::size_t i = index.at(p.frame);
    const hit::Frame& fr = b.frames[i];
    const int w = fr.camera.width, h = fr.camera.height;
    auto& raster = rasterizers[{w, h}];
    if (!raster) raster = std::make_unique<DepthRasterizer>(context, w, h);
    // The object posed in the camera frame, then every hand seen in this frame.
    const Eigen::Isometry3d camera_from_object = cop::isometry(p.T_camera_from_object);
    std::vector<float> vertices;
    std::vector<std::uint32_t> faces = object_faces;
    for (std::size_t v = 0; v < object.size(); v += 3) {
      const Eigen::Vector3d q =
          camera_from_object * (p.scale * Eigen::Vector3d(object[v], object[v + 1], object[v + 2]));
      vertices.insert(vertices.end(), {float(q.x()), float(q.y()), float(q.z())});
    }
    for (const auto& [side, hand] : b.hands) {
      if (!hand.T_camera_from_hand[i]) continue;
      const auto base = std::uint32_t(vertices.size() / 3);
      const float* first = &hand.vertices[i * hand.vertex_count * 3];
      vertices.insert(vertices.end(), first, first + hand.vertex_count * 3);
      for (std::uint32_t f : hand_faces.at(side)) faces.push_back(base + f);
    }
    const Intrinsics K{float(fr.camera.fx), float(fr.camera.fy), float(fr.camera.cx + 0.5),
                       float(fr.camera.cy + 0.5)};
    const DepthImage depth = raster->render(vertices, faces, K);
    std::vector<float> object_px(depth.face.size(), 0.0f), hand_px(depth.face.size(), 0.0f);
    const std::size_t object_triangles = object_faces.size() / 3;
    for (std::size_t q = 0; q < depth.face.size(); ++q) {
      if (depth.face[q] == DepthImage::kNoFace) continue;
      (depth.face[q] < object_triangles ? object_px : hand_px)[q] = 1.0f;
    }
    std::optional<io::Image> image;
    std::vector<std::uint8_t> mask;
    const io::ImageSize camera{w, h};
    if (fr.image)
      image = io::read_image(*fr.image, camera);
    else
      mask = io::mask_pixels(io::read_image(fr.object_mask, camera));
    results::write_overlay(directory / (std::to_string(p.frame) + ".png"), w, h,
                           results::overlay_rgb(image, mask, w, h, object_px, hand_px));
  }
}

void write_scene(const hit::Bundle& b, const std::vector<cop::FramePose>& poses,
                 const std::filesystem::path& file) {
  results::SceneMesh object;
  io::TriangleMesh mesh = hit::object_mesh_metres(b);
  object.vertices = std::move(mesh.vertices);
  object.faces = std::move(mesh.faces);
  const auto index = frame_indices(b);
  // One hand mesh topology for the scene: the first hand segment's; frames of a hand whose
  // faces differ (the other side, wound the other way) show no hand.
  const hit::HandTrack* shown = nullptr;
  for (const hit::Segment& s : b.segments)
    if (s.hand && !shown) shown = &b.hands.at(*s.hand);
  const std::vector<std::uint32_t> hand_faces =
      shown ? flat_faces(shown->topology) : std::vector<std::uint32_t>{};
  std::vector<results::SceneFrame> frames;
  const std::int64_t first = poses.empty() ? 0 : poses.front().frame;
  for (const cop::FramePose& p : poses) {
    results::SceneFrame f;
    f.time_s = double(p.frame - first) / kFramesPerSecond;
    f.T_world_from_object = p.T_world_from_object;
    f.scale = p.scale;
    const std::size_t i = index.at(p.frame);
    const hit::Segment& seg = b.segments[p.segment];
    if (seg.hand && shown) {
      const hit::HandTrack& hand = b.hands.at(*seg.hand);
      if (hand.T_camera_from_hand[i] && flat_faces(hand.topology) == hand_faces) {
        const Eigen::Isometry3d world_from_camera =
            b.frames[i].T_world_from_camera ? cop::isometry(*b.frames[i].T_world_from_camera)
                                            : Eigen::Isometry3d::Identity();
        for (std::size_t v = 0; v < hand.vertex_count; ++v) {
          const float* q = &hand.vertices[(i * hand.vertex_count + v) * 3];
          const Eigen::Vector3d w = world_from_camera * Eigen::Vector3d(q[0], q[1], q[2]);
          f.hand_vertices.insert(f.hand_vertices.end(), {float(w.x()), float(w.y()), float(w.z())});
        }
      }
    }
    frames.push_back(std::move(f));
  }
  results::write_scene_glb(file, object, hand_faces, frames);
}

}  // namespace copvk::outputs
