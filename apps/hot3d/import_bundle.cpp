#include "hot3d/import_bundle.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "cop/eigen_pose.h"
#include "copvk/engine/error.h"
#include "hit/grasp_timeline.h"
#include "hit/hand_topology.h"
#include "hot3d/hand_contacts.h"
#include "hot3d/object_models.h"
#include "hot3d/sample.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/npy.h"
#include "io/staged_directory.h"
#include "synth/frame_files.h"
#include "synth/frame_renderer.h"
#include "synth/poses.h"

namespace copvk::hot3d {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using cop::isometry;
using cop::matrix4;
using synth::Pose;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGraspTau = 0.5;  // the paper's eq. 1 threshold, `copvk grasps`' default
const char* const kSides[2] = {"left", "right"};

json matrix_json(const Matrix4& m) { return json(std::vector<double>(m.begin(), m.end())); }

const io::Hot3dCamera& choose_camera(const Hot3dSample& s, const std::string& label) {
  if (label.empty()) return s.cameras.front();
  std::string labels;
  for (const io::Hot3dCamera& c : s.cameras) {
    if (c.label == label) return c;
    labels += (labels.empty() ? "" : ", ") + c.label;
  }
  fail_input((s.directory / "camera_models.json").string() + ": no camera labelled \"" + label +
             "\"; expected one of " + labels);
}

struct Candidate {
  ObjectModel model;
  io::TriangleMesh mesh;
  std::map<std::string, std::vector<ContactSet>> contacts;
};

// The recording's objects that have a mesh, with their contact sets, and the chosen one.
std::size_t choose_object(const Hot3dSample& sample, const std::vector<ObjectModel>& models,
                          const WorldHands& hands, const ImportOptions& o,
                          std::vector<Candidate>& candidates, ImportReport& report) {
  for (const auto& [uid, poses] : sample.objects) {
    const auto model = std::find_if(models.begin(), models.end(),
                                    [&](const ObjectModel& m) { return m.uid == uid; });
    if (model == models.end()) {
      report.without_mesh.push_back(uid);
      continue;
    }
    Candidate c{*model, io::load_mesh(model->mesh), {}};
    if (c.mesh.face_count() == 0) fail_input(model->mesh.string() + ": the mesh has no triangles");
    c.contacts = hand_contacts(c.mesh, poses, hands);
    ObjectContacts summary{uid, model->name, 0, 0};
    for (std::size_t t = 0; t < sample.timestamps_ns.size(); ++t) {
      bool touched = false;
      for (const auto& [side, sets] : c.contacts) {
        touched |= !sets[t].empty();
        summary.contact_vertices += sets[t].size();
      }
      summary.contact_frames += touched;
    }
    report.objects.push_back(summary);
    candidates.push_back(std::move(c));
  }
  if (candidates.empty())
    fail_input((sample.directory / "dynamic_objects.csv").string() +
               ": none of its objects has a mesh in " + o.objects.string() +
               " (models_info.json original_id)");
  if (o.object.empty()) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < report.objects.size(); ++i) {
      const ObjectContacts &a = report.objects[i], &b = report.objects[best];
      if (a.contact_frames > b.contact_frames ||
          (a.contact_frames == b.contact_frames && a.contact_vertices > b.contact_vertices))
        best = i;
    }
    return best;
  }
  std::string known;
  for (std::size_t i = 0; i < report.objects.size(); ++i) {
    if (report.objects[i].name == o.object || report.objects[i].uid == o.object) {
      report.object_named = true;
      return i;
    }
    known +=
        (known.empty() ? "" : ", ") + report.objects[i].name + " (" + report.objects[i].uid + ")";
  }
  fail_input("--object " + o.object + ": not an object of " +
             (sample.directory / "dynamic_objects.csv").string() +
             " with a mesh; expected one of " + known);
}

}  // namespace

ImportReport import_hot3d_sample(const Context& context, const ImportOptions& o,
                                 const std::function<void()>& step) {
  if (!(o.scale > 0 && o.scale <= 1))
    fail_input("--scale " + std::to_string(o.scale) + ": expected a fraction in (0, 1]");
  const Hot3dSample sample = load_hot3d_sample(o.sequence);
  const std::vector<ObjectModel> models = load_object_models(o.objects);
  const io::Hot3dCamera& cam = choose_camera(sample, o.camera);
  const WorldHands hands = pose_hands(sample);
  const std::size_t F = sample.timestamps_ns.size();

  ImportReport report;
  std::vector<Candidate> candidates;
  const std::size_t chosen = choose_object(sample, models, hands, o, candidates, report);
  const Candidate& object = candidates[chosen];
  report.object_uid = object.model.uid;
  report.object_name = object.model.name;
  report.camera = cam.label;
  report.projection = cam.projection;
  const synth::CameraModel camera =
      synth::scaled({cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy}, o.scale);
  report.width = camera.width;
  report.height = camera.height;

  io::StagedDirectory out(o.output);
  const fs::path dir = out.path();
  synth::make_frame_folders(dir);
  synth::FrameRenderer renderer(context, camera, object.mesh, false);
  const std::vector<Matrix4>& T_world_from_object = sample.objects.at(object.model.uid);
  std::array<std::vector<double>, 2> vertices, T_camera_from_hand;
  std::array<bool, 2> always_seen = {true, true};
  std::vector<double> gt_objects, gt_cameras;
  json frames = json::array();
  const std::array<Pose, 2> in_world = {Pose::Identity(), Pose::Identity()};
  const std::size_t V = sample.hand_model.vertex_count();
  for (std::size_t t = 0; t < F; ++t) {
    step();
    const Matrix4 T_world_from_camera =
        matrix4(isometry(sample.T_world_from_headset[t]) * isometry(cam.T_device_from_camera));
    const Pose T_camera_from_world = isometry(T_world_from_camera).inverse();
    std::array<HandMesh, 2> meshes;
    for (int s = 0; s < 2; ++s) {
      if (!hands[t][s]) {
        always_seen[s] = false;
        vertices[s].insert(vertices[s].end(), V * 3, 0.0);
        T_camera_from_hand[s].insert(T_camera_from_hand[s].end(), 16, kNaN);
        continue;
      }
      meshes[s] = *hands[t][s];
      synth::append_transformed(vertices[s], meshes[s].vertices, T_camera_from_world);
      const Matrix4 T = matrix4(T_camera_from_world *
                                isometry(sample.hands[t].hands.at(s == 1).T_world_from_wrist));
      T_camera_from_hand[s].insert(T_camera_from_hand[s].end(), T.begin(), T.end());
    }
    synth::FrameImages images = renderer.render(isometry(T_world_from_camera),
                                                isometry(T_world_from_object[t]), meshes, in_world);
    report.object_pixels.push_back(
        std::size_t(std::count(images.object_mask.begin(), images.object_mask.end(), 1)));
    json record = synth::write_frame_files(dir, t, camera.width, camera.height, images);
    gt_objects.insert(gt_objects.end(), T_world_from_object[t].begin(),
                      T_world_from_object[t].end());
    gt_cameras.insert(gt_cameras.end(), T_world_from_camera.begin(), T_world_from_camera.end());
    record["frame"] = t;
    record["T_world_from_camera"] = matrix_json(T_world_from_camera);
    frames.push_back(record);
  }

  fs::copy_file(object.model.mesh, dir / "object.obj");
  json hands_json = json::object(), gt_hands = json::object();
  for (int s = 0; s < 2; ++s) {
    const std::string side = kSides[s];
    const std::vector<ContactSet>& sets = object.contacts.at(side);
    for (const ContactSet& c : sets) report.in_contact[side].push_back(c.size());
    io::write_npy(dir / (side + "_vertices.npy"), {F, V, 3}, vertices[s]);
    io::write_npy(dir / (side + "_T.npy"), {F, 4, 4}, T_camera_from_hand[s], io::NpyType::Float64);
    const std::string topology = side + "_topology.json";
    hit::write_hand_topology(
        dir / topology,
        umetrack_hand_mesh(sample.hand_model, std::vector<double>(UmeTrackModel::kAngles, 0.0),
                           matrix4(Pose::Identity()), s == 1));
    hands_json[side] = {{"topology", topology},
                        {"vertices", side + "_vertices.npy"},
                        {"T_camera_from_hand", side + "_T.npy"}};
    // HOT3D's hands are its ground truth: the same meshes serve as both, where the hand is
    // tracked in every frame (ground-truth vertices must be finite).
    if (!always_seen[s]) continue;
    const std::string contacts = "gt_" + side + "_contacts.json";
    io::write_text_file_atomic(
        dir / contacts, json{{"threshold_m", kContactDistance}, {"frames", sets}}.dump() + "\n");
    gt_hands[side] = {{"vertices", side + "_vertices.npy"}, {"contacts", contacts}};
  }
  io::write_npy(dir / "gt_T_world_from_object.npy", {F, 4, 4}, gt_objects, io::NpyType::Float64);
  io::write_npy(dir / "gt_T_world_from_camera.npy", {F, 4, 4}, gt_cameras, io::NpyType::Float64);

  hit::Bundle timeline;
  timeline.frames.resize(F);
  for (std::size_t t = 0; t < F; ++t) timeline.frames[t].number = std::int64_t(t);
  std::map<std::string, std::vector<ContactSet>> gt_contacts;
  for (int s = 0; s < 2; ++s)
    if (always_seen[s]) gt_contacts[kSides[s]] = object.contacts.at(kSides[s]);
  report.segments = hit::grasp_timeline(timeline, gt_contacts, kGraspTau);

  json object_json = {{"mesh", "object.obj"}, {"category", object.model.name}, {"mesh_units", "m"}};
  if (object.model.diameter) object_json["diameter"] = *object.model.diameter;
  if (!object.model.symmetry.empty()) object_json["symmetry"] = object.model.symmetry;
  // Quest 3 recordings' world has y up (the sample's resting objects stand on their y axes,
  // within 6 degrees of the world's); Aria's has z up.
  const json doc = {
      {"copvk_hit", 1.1},
      {"name", "hot3d_" + sample.directory.filename().string() + "_" + object.model.name},
      {"world", {{"up", {0, 1, 0}}}},
      {"object", object_json},
      {"camera", synth::camera_json(camera)},
      {"hands", hands_json},
      {"frames", frames},
      {"segments", hit::segments_json(report.segments)},
      {"ground_truth",
       {{"T_world_from_object", "gt_T_world_from_object.npy"},
        {"T_world_from_camera", "gt_T_world_from_camera.npy"},
        {"hands", gt_hands}}}};
  io::write_text_file_atomic(dir / "hit.json", doc.dump(1) + "\n");
  json objects = json::array();
  for (const ObjectContacts& c : report.objects)
    objects.push_back({{"uid", c.uid},
                       {"name", c.name},
                       {"contact_frames", c.contact_frames},
                       {"contact_vertices", c.contact_vertices}});
  const json provenance = {{"copvk_hot3d_import", 1},
                           {"sequence", fs::absolute(o.sequence).lexically_normal().string()},
                           {"object_uid", object.model.uid},
                           {"object_named", report.object_named},
                           {"objects", objects},
                           {"camera", cam.label},
                           {"projection", cam.projection},
                           {"scale", o.scale},
                           {"timestamps_ns", sample.timestamps_ns}};
  io::write_text_file_atomic(dir / "hot3d.json", provenance.dump(1) + "\n");
  out.commit();
  return report;
}

}  // namespace copvk::hot3d
