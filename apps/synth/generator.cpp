#include "synth/generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_distance.h"
#include "copvk/optim/geometry/mesh_symmetry.h"
#include "copvk/optim/metrics/contact_metrics.h"
#include "hit/hand_topology.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/npy.h"
#include "io/staged_directory.h"
#include "io/triangle_mesh.h"
#include "synth/frame_files.h"
#include "synth/frame_renderer.h"
#include "synth/hand_rig.h"
#include "synth/objects.h"
#include "synth/story.h"
#include "synth/timeline_plan.h"

namespace copvk::synth {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Fewer visible hand pixels than this at full resolution: the estimator finds no hand.
constexpr double kMinHandPixels = 50;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Random streams, one per purpose, so that one part's draws never shift another's.
enum Stream : std::uint64_t {
  kTimeline = 1,
  kStory,
  kHands,
  kMasks,
  kCameras,
  kInstance,
  kSide,
  kFrames
};

json matrix_json(const Pose& p) {
  json m = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(p.matrix()(r, c));
  return m;
}

void append_matrix(std::vector<double>& out, const Pose& p) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(p.matrix()(r, c));
}

double metres_per_unit(const std::string& units) {
  if (units == "m") return 1;
  if (units == "cm") return 0.01;
  if (units == "mm") return 0.001;
  fail_input("synth: --mesh-units \"" + units + "\": expected m, cm or mm");
}

// A rotation uniform over SO(3) (a normalised Gaussian quaternion).
Eigen::Matrix3d uniform_rotation(Random& random) {
  Eigen::Quaterniond q(random.normal(), random.normal(), random.normal(), random.normal());
  return q.normalized().toRotationMatrix();
}

io::TriangleMesh turned(io::TriangleMesh mesh, const Eigen::Matrix3d& R) {
  for (std::size_t i = 0; i + 2 < mesh.vertices.size(); i += 3) {
    const Eigen::Vector3d p =
        R * Eigen::Vector3d(mesh.vertices[i], mesh.vertices[i + 1], mesh.vertices[i + 2]);
    for (int c = 0; c < 3; ++c) mesh.vertices[i + c] = float(p[c]);
  }
  return mesh;
}

// The rotation that stands the given mesh up: its mesh_up axis onto z.
Eigen::Matrix3d standing(const SynthOptions& o) {
  return Eigen::Quaterniond::FromTwoVectors(o.mesh_up.normalized(), Eigen::Vector3d::UnitZ())
      .toRotationMatrix();
}

io::TriangleMesh template_mesh(const SynthOptions& o) {
  if (!o.object_mesh) return generated_object(o.category);
  io::TriangleMesh mesh = io::load_mesh(*o.object_mesh);
  if (mesh.face_count() == 0) fail_input(o.object_mesh->string() + ": the mesh has no triangles");
  const double scale = metres_per_unit(o.mesh_units);
  for (float& v : mesh.vertices) v = float(v * scale);
  return turned(mesh, standing(o));
}

std::vector<PlannedSegment> planned_timeline(const SynthOptions& o, Random& random,
                                             std::string* sampled_from) {
  if (o.frames < 2 || o.frames > 100000)
    fail_input("synth: --frames " + std::to_string(o.frames) + ": expected 2 to 100000");
  if (o.timeline && o.timeline_from)
    fail_input("synth: give --timeline or --timeline-from, not both");
  std::vector<PlannedSegment> plan;
  if (o.timeline_from)
    plan = sample_timeline(*o.timeline_from, o.frames, random, sampled_from);
  else if (o.timeline)
    plan = parse_timeline_spec(*o.timeline, o.frames);
  else
    plan = default_timeline(o.frames);
  return make_consistent(std::move(plan));
}

// Everything written per hand side over the frames.
struct HandTrackOut {
  std::vector<double> vertices, gt_vertices;
  std::vector<Pose> estimates;  // T_camera_from_hand as estimated
  json contacts = json::array();
  std::vector<std::size_t> visible_pixels;
  std::vector<bool> detected;
};

// A hand segment needs a frame where its hand is detected and the object seen. Where noise or
// a small hand took them all, the frame showing most of the hand counts as detected after all.
void ensure_detection(HandTrackOut& track, const std::vector<bool>& object_visible,
                      std::size_t first, std::size_t last) {
  std::optional<std::size_t> best;
  for (std::size_t t = first; t <= last; ++t) {
    if (!object_visible[t]) continue;
    if (track.detected[t]) return;
    if (track.visible_pixels[t] > 0 &&
        (!best || track.visible_pixels[t] > track.visible_pixels[*best]))
      best = t;
  }
  if (best) track.detected[*best] = true;
}

const char* transition_name(Transition t) {
  switch (t) {
    case Transition::None:
      return nullptr;
    case Transition::PickUp:
      return "pick-up";
    case Transition::Release:
      return "release";
    case Transition::Nudge:
      return "nudge";
    case Transition::Regrasp:
      return "regrasp";
  }
  return nullptr;
}

// Unstable Contact is contact: where an unstable segment next to a static one starts with its
// hand still reaching for the object (or ends with it drawing back), those frames show a resting,
// untouched object and belong to the static segment. Its boundary moves to the first (last)
// frame with a ground-truth contact, leaving the unstable segment at least 3 frames.
std::vector<PlannedSegment> contact_aligned(std::vector<PlannedSegment> segments,
                                            const std::array<HandTrackOut, 2>& tracks) {
  constexpr int kMinUnstable = 3;
  std::size_t first = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    PlannedSegment& s = segments[i];
    if (s.type == hit::SegmentType::Unstable && s.hand) {
      const json& contacts = tracks[*s.hand == "left" ? 0 : 1].contacts;
      const auto touching = [&](std::size_t t) { return !contacts[t].empty(); };
      if (i > 0 && segments[i - 1].type == hit::SegmentType::Static) {
        int move = 0;
        while (move < s.frames - kMinUnstable && !touching(first + std::size_t(move))) ++move;
        segments[i - 1].frames += move;
        s.frames -= move;
        first += std::size_t(move);
      }
      if (i + 1 < segments.size() && segments[i + 1].type == hit::SegmentType::Static) {
        const std::size_t last = first + std::size_t(s.frames) - 1;
        int move = 0;
        while (move < s.frames - kMinUnstable && !touching(last - std::size_t(move))) ++move;
        s.frames -= move;
        segments[i + 1].frames += move;
      }
    }
    first += std::size_t(s.frames) - 1;
  }
  return segments;
}

// object.symmetry (BOP style, metres) for a template that turns onto itself about its vertical
// axis, else null: a continuous axis, or the half turn; in the frame the mesh is written in,
// R x the template's.
json object_symmetry(const io::TriangleMesh& mesh, const Eigen::Matrix3d& R) {
  const std::vector<double> vertices(mesh.vertices.begin(), mesh.vertices.end());
  const DetectedSymmetry s = detect_vertical_symmetry(vertices, mesh.faces);
  const Eigen::Vector3d& c = s.axis_point;
  const Eigen::Vector3d axis = R.col(2), offset = R * c;
  Pose half_turn = rotation_about(c, Eigen::Vector3d::UnitZ(), std::numbers::pi);
  Pose to = Pose::Identity();
  to.linear() = R;
  half_turn = to * half_turn * to.inverse();
  switch (s.kind) {
    case VerticalSymmetry::Continuous:
      return {{"symmetries_continuous",
               json::array({{{"axis", {axis.x(), axis.y(), axis.z()}},
                             {"offset", {offset.x(), offset.y(), offset.z()}}}})}};
    case VerticalSymmetry::HalfTurn:
      return {{"symmetries_discrete", json::array({matrix_json(half_turn)})}};
    case VerticalSymmetry::None:
      break;
  }
  return nullptr;
}

}  // namespace

SynthSummary generate_bundle(const Context& context, const SynthOptions& o,
                             const std::function<void(std::size_t, std::size_t)>& step) {
  Random root(o.seed);
  Random timeline_random = root.fork(kTimeline), story_random = root.fork(kStory),
         hand_random = root.fork(kHands), mask_random = root.fork(kMasks),
         camera_random = root.fork(kCameras), instance_random = root.fork(kInstance),
         side_random = root.fork(kSide), frame_random = root.fork(kFrames);
  // The written mesh is object_frame x the template; the written world is world x the story's.
  const Eigen::Matrix3d object_frame = o.random_object_frame
                                           ? uniform_rotation(frame_random)
                                           : Eigen::Matrix3d(standing(o).transpose());
  Pose world = Pose::Identity();
  if (o.random_world_up) world.linear() = uniform_rotation(frame_random);
  Pose object_from_written = Pose::Identity();
  object_from_written.linear() = object_frame.transpose();
  const NoiseSettings noise = noise_settings(o.noise);
  const CameraModel camera = scaled(camera_model(o.camera), o.image_scale);
  const io::TriangleMesh templ = template_mesh(o);
  const bool mismatch = o.instance_mismatch && o.noise != NoiseLevel::None;
  const io::TriangleMesh instance = mismatch ? instance_of(templ, noise, instance_random) : templ;

  SynthSummary summary;
  const auto plan = planned_timeline(o, timeline_random, &summary.sampled_from);
  const HandSide main_side =
      o.hand ? *o.hand : (side_random.uniform() < 0.5 ? HandSide::Left : HandSide::Right);
  const std::array<HandRig, 2> rigs = hand_rigs(o.hand_model);
  const Story story = make_story(instance, plan, rigs, main_side, o.fingers_off, story_random);
  const std::size_t F = story.frames.size();

  io::StagedDirectory out(o.output);
  make_frame_folders(out.path());
  const double min_hand_pixels = kMinHandPixels * o.image_scale * o.image_scale;
  FrameRenderer renderer(context, camera, instance);
  const std::vector<double> instance_vertices(instance.vertices.begin(), instance.vertices.end());
  const MeshDistance surface(instance_vertices, instance.faces);
  std::array<HandTrackOut, 2> tracks;
  std::array<CorrelatedNoise, 2> wrist_t = {CorrelatedNoise(3, noise.wrist_m),
                                            CorrelatedNoise(3, noise.wrist_m)};
  std::array<CorrelatedNoise, 2> wrist_r = {
      CorrelatedNoise(3, noise.wrist_deg * std::numbers::pi / 180 / std::sqrt(3.0)),
      CorrelatedNoise(3, noise.wrist_deg * std::numbers::pi / 180 / std::sqrt(3.0))};
  std::array<CorrelatedNoise, 2> fingers = {
      CorrelatedNoise(rigs[0].articulation_size(), noise.finger_rad),
      CorrelatedNoise(rigs[1].articulation_size(), noise.finger_rad)};
  CorrelatedNoise camera_t(3, noise.camera_m, 0.9),
      camera_r(3, noise.camera_deg * std::numbers::pi / 180, 0.9);
  std::vector<double> gt_T_world_from_object, gt_T_world_from_camera;
  json frames = json::array();
  std::vector<bool> object_visible(F);

  for (std::size_t t = 0; t < F; ++t) {
    step(t, F);
    const FrameTruth& truth = story.frames[t];
    std::array<HandMesh, 2> meshes;
    std::array<Pose, 2> T_world_from_hand;
    for (int s = 0; s < 2; ++s) {
      meshes[s] = rigs[s].pose(truth.hands[s].theta);
      T_world_from_hand[s] = truth.hands[s].T_world_from_hand;
    }
    FrameImages images = renderer.render(truth.T_world_from_camera, truth.T_world_from_object,
                                         meshes, T_world_from_hand);
    const std::size_t object_pixels =
        std::size_t(std::count(images.object_mask.begin(), images.object_mask.end(), 1));
    object_visible[t] = object_pixels > 0;
    const Pose T_camera_from_world = truth.T_world_from_camera.inverse();
    for (int s = 0; s < 2; ++s) {
      HandTrackOut& track = tracks[s];
      const std::size_t visible =
          std::size_t(std::count(images.hand_mask[s].begin(), images.hand_mask[s].end(), 1));
      const std::vector<double>& dt = wrist_t[s].next(hand_random);
      const std::vector<double>& dr = wrist_r[s].next(hand_random);
      const std::vector<double>& dtheta = fingers[s].next(hand_random);
      const bool missed = hand_random.uniform() < noise.miss_rate;
      const Pose T_camera_from_hand = T_camera_from_world * T_world_from_hand[s];
      append_transformed(track.gt_vertices, meshes[s].vertices, T_camera_from_hand);
      track.visible_pixels.push_back(visible);
      track.detected.push_back(double(visible) >= min_hand_pixels && !missed);
      std::vector<double> theta = truth.hands[s].theta;
      for (std::size_t i = 0; i < theta.size(); ++i) theta[i] += dtheta[i];
      const Pose estimate = perturbed(T_camera_from_hand, dt.data(), dr.data());
      append_transformed(track.vertices, rigs[s].pose_vertices(rigs[s].clamp(theta)), estimate);
      track.estimates.push_back(estimate);
      const Pose T_object_from_hand = truth.T_world_from_object.inverse() * T_world_from_hand[s];
      std::vector<double> in_object;
      append_transformed(in_object, meshes[s].vertices, T_object_from_hand);
      track.contacts.push_back(contact_set(surface, in_object));
      perturb_mask(images.hand_mask[s], camera.width, camera.height, noise.mask_px,
                   noise.holes_per_frame, mask_random);
    }
    perturb_mask(images.object_mask, camera.width, camera.height, noise.mask_px,
                 noise.holes_per_frame, mask_random);
    json record = write_frame_files(out.path(), t, camera.width, camera.height, images);

    const Pose camera_estimate =
        perturbed(truth.T_world_from_camera, camera_t.next(camera_random).data(),
                  camera_r.next(camera_random).data());
    append_matrix(gt_T_world_from_object, world * truth.T_world_from_object * object_from_written);
    append_matrix(gt_T_world_from_camera, world * truth.T_world_from_camera);
    record["frame"] = t;
    record["T_world_from_camera"] = matrix_json(world * camera_estimate);
    frames.push_back(record);
  }

  json segments = json::array(), planned = json::array();
  std::size_t first = 0;
  const std::vector<PlannedSegment> timeline = contact_aligned(story.segments, tracks);
  for (std::size_t i = 0; i < timeline.size(); ++i) {
    const auto& s = timeline[i];
    const std::size_t last = first + std::size_t(s.frames) - 1;
    const json hand = s.hand ? json(*s.hand) : json(nullptr);
    segments.push_back({{"type", hit::segment_type_name(s.type)},
                        {"first", first},
                        {"last", last},
                        {"hand", hand}});
    const char* transition = transition_name(s.transition);
    planned.push_back({{"type", hit::segment_type_name(s.type)},
                       {"first", first},
                       {"last", last},
                       {"hand", hand},
                       {"transition", transition ? json(transition) : json(nullptr)}});
    summary.timeline += (i ? ", " : "") + std::string(hit::segment_type_name(s.type)) + " " +
                        std::to_string(first) + "-" + std::to_string(last);
    if (s.hand) ensure_detection(tracks[*s.hand == "left" ? 0 : 1], object_visible, first, last);
    bool fittable = false;
    for (std::size_t t = first; t <= last; ++t)
      fittable |= object_visible[t] && (!s.hand || tracks[*s.hand == "left" ? 0 : 1].detected[t]);
    if (!fittable)
      fail_input("synth: seed " + std::to_string(o.seed) + ": segment " + std::to_string(i) + " (" +
                 hit::segment_type_name(s.type) + " " + std::to_string(first) + "-" +
                 std::to_string(last) +
                 ") has no frame with the object and its hand in view; try another seed");
    first = last;
  }

  const fs::path dir = out.path();
  io::write_obj(dir / "object.obj", turned(templ, object_frame));
  if (mismatch) io::write_obj(dir / "instance.obj", turned(instance, object_frame));
  json hands = json::object(), gt_hands = json::object();
  for (int s = 0; s < 2; ++s) {
    const std::string side = s == 0 ? "left" : "right";
    const std::size_t V = rigs[s].vertex_count();
    io::write_npy(dir / (side + "_vertices.npy"), {F, V, 3}, tracks[s].vertices);
    std::vector<double> T_camera_from_hand;
    for (std::size_t t = 0; t < F; ++t) {
      if (tracks[s].detected[t])
        append_matrix(T_camera_from_hand, tracks[s].estimates[t]);
      else
        T_camera_from_hand.insert(T_camera_from_hand.end(), 16, kNaN);
    }
    io::write_npy(dir / (side + "_T.npy"), {F, 4, 4}, T_camera_from_hand, io::NpyType::Float64);
    io::write_npy(dir / ("gt_" + side + "_vertices.npy"), {F, V, 3}, tracks[s].gt_vertices);
    io::write_text_file_atomic(
        dir / ("gt_" + side + "_contacts.json"),
        json{{"threshold_m", kContactDistance}, {"frames", tracks[s].contacts}}.dump() + "\n");
    const std::string topology = side + "_topology.json";
    hit::write_hand_topology(dir / topology, rigs[s].pose(rigs[s].closure_pose({})));
    hands[side] = {{"topology", topology},
                   {"vertices", side + "_vertices.npy"},
                   {"T_camera_from_hand", side + "_T.npy"}};
    gt_hands[side] = {{"vertices", "gt_" + side + "_vertices.npy"},
                      {"contacts", "gt_" + side + "_contacts.json"}};
  }
  io::write_npy(dir / "gt_T_world_from_object.npy", {F, 4, 4}, gt_T_world_from_object,
                io::NpyType::Float64);
  io::write_npy(dir / "gt_T_world_from_camera.npy", {F, 4, 4}, gt_T_world_from_camera,
                io::NpyType::Float64);

  json ground_truth = {{"T_world_from_object", "gt_T_world_from_object.npy"},
                       {"T_world_from_camera", "gt_T_world_from_camera.npy"},
                       {"hands", gt_hands}};
  if (mismatch) ground_truth["object_mesh"] = "instance.obj";
  const std::string& category = o.category;
  const Eigen::Vector3d up = world.linear().col(2);
  json doc = {{"copvk_hit", 1.1},
              {"name", "synth_" + category + "_seed" + std::to_string(o.seed)},
              {"world", {{"up", {up.x(), up.y(), up.z()}}}},
              {"object", {{"mesh", "object.obj"}, {"category", category}, {"mesh_units", "m"}}},
              {"camera", camera_json(camera)},
              {"hands", hands},
              {"frames", frames},
              {"segments", segments},
              {"ground_truth", ground_truth}};
  if (json symmetry = object_symmetry(templ, object_frame); !symmetry.is_null())
    doc["object"]["symmetry"] = symmetry;
  io::write_text_file_atomic(dir / "hit.json", doc.dump(1) + "\n");
  const NoiseSettings& n = noise;
  json settings = {{"copvk_synth", 1},
                   {"seed", o.seed},
                   {"category", category},
                   {"object", o.object_mesh ? json(o.object_mesh->string()) : json("generated")},
                   {"camera", o.camera},
                   {"main_hand", side_name(main_side)},
                   {"hand_model", rigs[0].model_name()},
                   {"fingers_off", o.fingers_off},
                   {"noise", noise_level_name(o.noise)},
                   {"object_frame", o.random_object_frame ? "random" : "as-given"},
                   {"mesh_up", {o.mesh_up.x(), o.mesh_up.y(), o.mesh_up.z()}},
                   {"world_up", o.random_world_up ? "random" : "z"},
                   {"noise_settings",
                    {{"wrist_m", n.wrist_m},
                     {"wrist_deg", n.wrist_deg},
                     {"finger_rad", n.finger_rad},
                     {"miss_rate", n.miss_rate},
                     {"mask_px", n.mask_px},
                     {"holes_per_frame", n.holes_per_frame},
                     {"camera_m", n.camera_m},
                     {"camera_deg", n.camera_deg}}},
                   {"instance_mismatch", mismatch},
                   {"sampled_from", summary.sampled_from},
                   {"timeline", planned}};
  io::write_text_file_atomic(dir / "synth.json", settings.dump(1) + "\n");
  out.commit();
  summary.frames = F;
  summary.segments = timeline.size();
  return summary;
}

}  // namespace copvk::synth
