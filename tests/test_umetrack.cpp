// UmeTrack's hand model: posing checked against an independent composition of the joint
// rotations, then on the real hands of the HOT3D sample.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "copvk/optim/hands/umetrack_hand.h"
#include "io/hot3d_io.h"
#include "io/umetrack_io.h"
#include "shared_data.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

// A model of 17 vertices, vertex b bound wholly to bone b.
UmeTrackModel one_vertex_per_bone(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  UmeTrackModel m;
  for (int j = 0; j < 22; ++j) {
    Eigen::Vector3d a(n(rng), n(rng), n(rng));
    a.normalize();
    m.joint_rotation_axes.push_back({a.x(), a.y(), a.z()});
    m.joint_rest_positions.push_back({0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng)});
  }
  for (int b = 0; b < UmeTrackModel::kFrames; ++b) {
    for (int c = 0; c < 3; ++c) m.mesh_vertices.push_back(0.05 * n(rng));
    for (int k = 0; k < UmeTrackModel::kFrames; ++k)
      m.dense_bone_weights.push_back(k == b ? 1.0 : 0.0);
  }
  m.mesh_triangles = {0, 1, 2, 3, 4, 5};
  return m;
}

}  // namespace

TEST_CASE("UmeTrack: each bone rotates its vertices about the rest positions of its joints",
          "[optim]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.5);
  const UmeTrackModel m = one_vertex_per_bone(rng);
  std::vector<double> angles(22);
  for (double& a : angles) a = n(rng);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  std::array<double, 16> wrist{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) wrist[4 * i + j] = R(i, j);
    wrist[4 * i + 3] = 0.1 * (i + 1);
  }
  wrist[15] = 1;
  for (bool right : {false, true}) {
    const auto posed = pose_umetrack(m, angles, wrist, right);
    for (int b = 0; b < UmeTrackModel::kFrames; ++b) {
      INFO("bone " << b << (right ? " right" : " left"));
      Eigen::Vector3d q(m.mesh_vertices[3 * b], m.mesh_vertices[3 * b + 1],
                        m.mesh_vertices[3 * b + 2]);
      if (b >= 2) {
        // Finger f, bone k (0..2) moves with joints 4f .. 4f + k + 1, the outermost applied first.
        const int f = (b - 2) / 3, k = (b - 2) % 3;
        for (int j = 4 * f + k + 1; j >= 4 * f; --j) {
          const Eigen::Vector3d axis(m.joint_rotation_axes[j][0], m.joint_rotation_axes[j][1],
                                     m.joint_rotation_axes[j][2]);
          const Eigen::Vector3d rest(m.joint_rest_positions[j][0], m.joint_rest_positions[j][1],
                                     m.joint_rest_positions[j][2]);
          q = Eigen::AngleAxisd(angles[j], axis) * (q - rest) + rest;
        }
      }
      if (right) q.x() = -q.x();
      const Eigen::Vector3d world = R * q + Eigen::Vector3d(0.1, 0.2, 0.3);
      for (int c = 0; c < 3; ++c) CHECK(posed[3 * b + c] == Approx(world[c]).margin(1e-12));
    }
  }
  CHECK(umetrack_triangles(m, true) == std::vector<std::uint32_t>{0, 2, 1, 3, 5, 4});
  CHECK_THROWS_WITH(pose_umetrack(m, std::vector<double>(19, 0.0), wrist, false),
                    Contains("19 joint angles; expected at least 20"));
}

TEST_CASE("UmeTrack: the real HOT3D hands sit at their wrists, rigid under zero angles", "[data]") {
  if (!shared_data_available()) return;
  const UmeTrackModel generic =
      io::load_umetrack_model(kSharedData / "hands/umetrack/generic_hand_model.json");
  CHECK(generic.vertex_count() == 788);
  CHECK(generic.mesh_triangles.size() == 1544 * 3);
  REQUIRE(generic.joint_limits.size() == generic.joint_rotation_axes.size());
  for (const auto& [lower, upper] : generic.joint_limits) CHECK(lower <= upper);
  CHECK(generic.joint_limits[6][1] == Approx(1.8824622631));  // the index finger's middle joint
  const auto dir = kSharedData / "hot3d_sample/Quest3/P0002_273c2819";
  const UmeTrackModel profile = io::load_umetrack_model(dir / "umetrack_hand_user_profile.json");
  REQUIRE(profile.vertex_count() == 788);
  const auto frames = io::load_umetrack_trajectory(dir / "umetrack_hand_pose_trajectory.jsonl");
  REQUIRE(frames.size() == 15);
  std::map<bool, std::vector<double>> previous;
  for (const auto& f : frames) {
    REQUIRE(f.hands.size() == 2);
    for (const auto& [right, pose] : f.hands) {
      INFO("frame " << f.timestamp_ns << (right ? " right" : " left"));
      const auto posed = pose_umetrack(profile, pose.joint_angles, pose.T_world_from_wrist, right);
      const auto rigid =
          pose_umetrack(profile, std::vector<double>(22, 0.0), pose.T_world_from_wrist, right);
      const Eigen::Vector3d wrist(pose.T_world_from_wrist[3], pose.T_world_from_wrist[7],
                                  pose.T_world_from_wrist[11]);
      double nearest = 1e9, farthest = 0, palm_error = 0;
      for (std::size_t v = 0; v < profile.vertex_count(); ++v) {
        const Eigen::Vector3d p(posed[3 * v], posed[3 * v + 1], posed[3 * v + 2]);
        nearest = std::min(nearest, (p - wrist).norm());
        farthest = std::max(farthest, (p - wrist).norm());
        // Under zero angles the hand is the profile's mesh moved rigidly by the wrist.
        Eigen::Vector3d rest(profile.mesh_vertices[3 * v], profile.mesh_vertices[3 * v + 1],
                             profile.mesh_vertices[3 * v + 2]);
        if (right) rest.x() = -rest.x();
        Eigen::Vector3d moved = wrist;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) moved[i] += pose.T_world_from_wrist[4 * i + j] * rest[j];
        for (int c = 0; c < 3; ++c) REQUIRE(rigid[3 * v + c] == Approx(moved[c]).margin(1e-6));
        // Vertices bound to the root and wrist bones do not move with the fingers.
        const double palm =
            profile.dense_bone_weights[17 * v] + profile.dense_bone_weights[17 * v + 1];
        if (palm > 0.999)
          palm_error = std::max(
              palm_error,
              (p - Eigen::Vector3d(rigid[3 * v], rigid[3 * v + 1], rigid[3 * v + 2])).norm());
      }
      CHECK(nearest < 0.03);   // the mesh starts at the wrist
      CHECK(farthest > 0.12);  // and spans an adult hand
      CHECK(farthest < 0.25);
      CHECK(palm_error < 1e-4 * (1 + farthest));  // metres
      if (previous.count(right)) {                // 30 fps: smooth motion between frames
        double step = 0;
        for (std::size_t i = 0; i < posed.size(); ++i)
          step = std::max(step, std::abs(posed[i] - previous[right][i]));
        CHECK(step < 0.03);
      }
      previous[right] = posed;
    }
  }
}

TEST_CASE("UmeTrack files: errors name the file and what was expected", "[io]") {
  test::TempDir dir;
  dir.write("m.json", R"({"hand_model": {"joint_rotation_axes": [[1, 0, 0]]}})");
  CHECK_THAT(test::error_message([&] { io::load_umetrack_model(dir / "m.json"); }),
             Contains("m.json") && Contains("'joint_rest_positions' is missing"));
  dir.write("l.json", R"({"joint_rotation_axes": [[1, 0, 0]], "joint_rest_positions": [[0, 0, 0]],
                          "joint_limits": [[1, 0]]})");
  CHECK_THAT(test::error_message([&] { io::load_umetrack_model(dir / "l.json"); }),
             Contains("l.json") && Contains("lower bound exceeds its upper bound"));
  dir.write("t.jsonl", "{\"timestamp_ns\": 1, \"hand_poses\": {\"2\": {}}}\n");
  CHECK_THAT(test::error_message([&] { io::load_umetrack_trajectory(dir / "t.jsonl"); }),
             Contains("t.jsonl:1:") && Contains("hand '2'"));
  dir.write("u.jsonl", "{\"timestamp_ns\": 1}\n");
  CHECK_THAT(test::error_message([&] { io::load_umetrack_trajectory(dir / "u.jsonl"); }),
             Contains("u.jsonl:1: not a UmeTrack pose line"));
}

TEST_CASE("UmeTrack: derived contact regions are fingertip pads and palm areas", "[data]") {
  if (!shared_data_available()) return;
  const UmeTrackModel m =
      io::load_umetrack_model(kSharedData / "hands/umetrack/generic_hand_model.json");
  const auto regions = umetrack_contact_regions(m);
  REQUIRE(regions.size() == 8);
  std::set<std::uint32_t> seen;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    INFO("region " << r << ": " << regions[r].size() << " vertices");
    CHECK(regions[r].size() >= (r < 5 ? 5u : 8u));
    CHECK(regions[r].size() <= (r < 5 ? 30u : 90u));
    for (std::uint32_t v : regions[r]) REQUIRE(seen.insert(v).second);  // disjoint
  }
  const auto centroid = [](const std::vector<double>& vertices,
                           const std::vector<std::uint32_t>& idx) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t v : idx)
      c += Eigen::Vector3d(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]);
    return Eigen::Vector3d(c / double(idx.size()));
  };
  // Pads lie near their finger's last joint-to-tip bone: within 2.5 cm of the distal joint, and
  // on the side the finger flexes toward, so flexing the distal joint presses them forward.
  const std::array<double, 16> I = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const std::vector<double> rest = pose_umetrack(m, std::vector<double>(22, 0.0), I, false);
  for (int f = 0; f < 5; ++f) {
    INFO("finger " << f);
    const auto& j = m.joint_rest_positions[4 * f + 3];
    const Eigen::Vector3d pad = centroid(rest, regions[f]);
    CHECK((pad - Eigen::Vector3d(j[0], j[1], j[2])).norm() < 0.025);
    std::vector<double> angles(22, 0.0);
    angles[4 * f + 3] = 0.4;
    const Eigen::Vector3d flexed = centroid(pose_umetrack(m, angles, I, false), regions[f]);
    const Eigen::Vector3d bone_end = pad - Eigen::Vector3d(j[0], j[1], j[2]);
    CHECK((flexed - pad).norm() > 0.002);
    CHECK((flexed - pad).normalized().dot(bone_end.normalized()) < 0.5);  // it swings, not slides
  }
  // The palm areas: distal ones nearer the fingers than the proximal one, index side apart from
  // the pinky side.
  const Eigen::Vector3d index_side = centroid(rest, regions[5]),
                        pinky_side = centroid(rest, regions[6]),
                        proximal = centroid(rest, regions[7]);
  const auto& mcp = m.joint_rest_positions[8];
  const Eigen::Vector3d along = Eigen::Vector3d(mcp[0], mcp[1], mcp[2]).normalized();
  CHECK(index_side.dot(along) > proximal.dot(along));
  CHECK(pinky_side.dot(along) > proximal.dot(along));
  CHECK((index_side - pinky_side).norm() > 0.015);
  const HandMesh mesh = umetrack_hand_mesh(m, std::vector<double>(22, 0.0), I, true);
  CHECK(mesh.contact_regions == regions);
  CHECK(mesh.normals.size() == mesh.vertices.size());
}

TEST_CASE("HOT3D pose tables and camera models: read, and errors name the file and line", "[io]") {
  test::TempDir dir;
  const std::string header =
      "object_uid,timestamp[ns],t_wo_x[m],t_wo_y[m],t_wo_z[m],q_wo_w,q_wo_x,q_wo_y,q_wo_z\n";
  dir.write("poses.csv", header + "7,100,0.1,0.2,0.3,0,0,0,1.5\n");
  const auto poses = io::load_hot3d_pose_csv(dir / "poses.csv");
  REQUIRE(poses.size() == 1);
  CHECK(poses[0].uid == "7");
  CHECK(poses[0].timestamp_ns == 100);
  // q = (0, 0, 0, 1.5) normalises to a half turn about z.
  const std::array<double, 16> want = {-1, 0, 0, 0.1, 0, -1, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1};
  for (int i = 0; i < 16; ++i)
    CHECK(poses[0].T_world_from_local[i] == Approx(want[i]).margin(1e-12));
  dir.write("bad_header.csv", "uid,t\n");
  CHECK_THAT(test::error_message([&] { io::load_hot3d_pose_csv(dir / "bad_header.csv"); }),
             Contains("bad_header.csv:1: expected the header object_uid,timestamp[ns]"));
  dir.write("bad_q.csv", header + "7,100,0,0,0,0,0,0,0\n");
  CHECK_THAT(test::error_message([&] { io::load_hot3d_pose_csv(dir / "bad_q.csv"); }),
             Contains("bad_q.csv:2: q_wo_wxyz is not a rotation quaternion"));
  dir.write("short.csv", header + "7,100,0,0\n");
  CHECK_THAT(test::error_message([&] { io::load_hot3d_pose_csv(dir / "short.csv"); }),
             Contains("short.csv:2: expected 9 comma-separated values"));
  dir.write("cams.json", R"([{"label": "a", "projectionModelType": "PINHOLE", "imageWidth": 64,
      "imageHeight": 48, "projectionParams": [50, 51, 32, 24],
      "T_Device_Camera": {"translation_xyz": [1, 2, 3], "quaternion_wxyz": [1, 0, 0, 0]}}])");
  const auto cams = io::load_hot3d_camera_models(dir / "cams.json");
  REQUIRE(cams.size() == 1);
  CHECK(cams[0].fy == 51);
  CHECK(cams[0].T_device_from_camera[7] == 2);
  dir.write("cams_bad.json", R"([{"label": "a"}])");
  CHECK_THAT(test::error_message([&] { io::load_hot3d_camera_models(dir / "cams_bad.json"); }),
             Contains("cams_bad.json: [0]: expected label, projectionModelType"));
}

TEST_CASE("HOT3D sample: headset poses and Quest 3 cameras read", "[data]") {
  if (!shared_data_available()) return;
  const auto dir = kSharedData / "hot3d_sample/Quest3/P0002_273c2819";
  const auto headset = io::load_hot3d_pose_csv(dir / "headset_trajectory.csv");
  CHECK(headset.size() == 15);
  const auto cams = io::load_hot3d_camera_models(dir / "camera_models.json");
  REQUIRE(cams.size() == 2);
  CHECK(cams[0].label == "camera-slam-left");
  CHECK(cams[0].width == 1280);
  CHECK(cams[0].height == 1024);
  CHECK(cams[0].fx == Approx(504.593));
}
