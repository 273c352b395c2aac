// The MANO layer on a synthetic model with MANO's keys, shapes and kinematic tree (the real
// model cannot be redistributed): each stage checked on its own.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include <cstdlib>

#include "copvk/optim/hands/mano_hand.h"
#include "io/mano_io.h"

using namespace copvk;

namespace {

ManoModel synthetic_mano(std::size_t V, std::uint32_t seed, bool blend_shapes) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::uniform_int_distribution<int> joint(0, 15);
  ManoModel m;
  for (std::size_t i = 0; i < V * 3; ++i) m.v_template.push_back(0.05 * n(rng));
  for (std::size_t i = 0; i < V * 3 * 10; ++i)
    m.shapedirs.push_back(blend_shapes ? 0.001 * n(rng) : 0.0);
  for (std::size_t i = 0; i < V * 3 * 135; ++i)
    m.posedirs.push_back(blend_shapes ? 0.001 * n(rng) : 0.0);
  // Each joint regressed from a few vertices, as MANO's sparse J_regressor is.
  m.J_regressor.assign(16 * V, 0.0);
  for (int j = 0; j < 16; ++j)
    for (int k = 0; k < 4; ++k) m.J_regressor[j * V + (j * 5 + k * 3) % V] = 0.25;
  m.weights.assign(V * 16, 0.0);
  for (std::size_t u = 0; u < V; ++u) m.weights[u * 16 + u % 16] = 1.0;  // vertex u on joint u % 16
  m.parents = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14};
  for (std::uint32_t f = 0; f + 2 < V; f += 3) m.faces.insert(m.faces.end(), {f, f + 1, f + 2});
  for (int i = 0; i < 45 * 45; ++i) m.hands_components.push_back(0.3 * n(rng));
  for (int i = 0; i < 45; ++i) m.hands_mean.push_back(0.2 * n(rng));
  return m;
}

Eigen::Vector3d at(const std::vector<double>& xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

Eigen::Vector3d joint_of(const ManoModel& m, const std::vector<double>& v, int j) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t u = 0; u < m.vertex_count(); ++u)
    p += m.J_regressor[j * m.vertex_count() + u] * at(v, u);
  return p;
}

}  // namespace

TEST_CASE("MANO: the flat rest pose is the template, shaped by the betas", "[optim]") {
  const ManoModel m = synthetic_mano(40, 1, true);
  ManoParams p;
  p.flat_hand_mean = true;
  const ManoOutput rest = mano_forward(m, p);
  for (std::size_t i = 0; i < rest.vertices.size(); ++i)
    CHECK(rest.vertices[i] == Approx(m.v_template[i]).margin(1e-12));
  p.betas = {1, -2, 0.5, 0, 0, 0, 0, 0, 0, 3};
  p.transl = {0.1, 0.2, 0.3};
  const ManoOutput shaped = mano_forward(m, p);
  std::vector<double> expected(m.v_template);
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int k = 0; k < 10; ++k) expected[i] += m.shapedirs[i * 10 + k] * p.betas[k];
  for (std::size_t u = 0; u < m.vertex_count(); ++u) {
    const Eigen::Vector3d want = at(expected, u) + Eigen::Vector3d(0.1, 0.2, 0.3);
    for (int c = 0; c < 3; ++c) CHECK(shaped.vertices[3 * u + c] == Approx(want[c]).margin(1e-12));
  }
  for (int j = 0; j < 16; ++j) {
    const Eigen::Vector3d want = joint_of(m, expected, j) + Eigen::Vector3d(0.1, 0.2, 0.3);
    for (int c = 0; c < 3; ++c) CHECK(shaped.joints[3 * j + c] == Approx(want[c]).margin(1e-12));
  }
}

TEST_CASE("MANO: the hand mesh carries the posed vertices, normals and the given regions",
          "[optim]") {
  const ManoModel m = synthetic_mano(40, 1, true);
  ManoParams p;
  p.betas = {0.5, -1, 0, 0, 0, 0, 0, 0, 0, 0};
  p.hand_pose[4] = 0.7;
  const std::vector<std::vector<std::uint32_t>> regions = {{1, 2}, {3}, {4}, {5},
                                                           {6},    {7}, {8}, {9}};
  const HandMesh mesh = mano_hand_mesh(m, p, regions);
  CHECK(mesh.vertices == mano_forward(m, p).vertices);
  CHECK(mesh.faces == m.faces);
  CHECK(mesh.contact_regions == regions);
  REQUIRE(mesh.normals.size() == mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.normals.size(); v += 3) {
    const double n = std::hypot(mesh.normals[v], mesh.normals[v + 1], mesh.normals[v + 2]);
    CHECK((n == Approx(1).margin(1e-5) || n == 0));
  }
}

TEST_CASE("MANO: the global rotation turns the whole hand about the root joint", "[optim]") {
  const ManoModel m = synthetic_mano(40, 2, false);
  ManoParams p;
  p.flat_hand_mean = true;
  p.global_orient = {0.3, -0.8, 0.5};
  const ManoOutput out = mano_forward(m, p);
  const Eigen::Vector3d w(0.3, -0.8, 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  const Eigen::Vector3d root = joint_of(m, m.v_template, 0);
  for (std::size_t u = 0; u < m.vertex_count(); ++u) {
    const Eigen::Vector3d want = R * (at(m.v_template, u) - root) + root;
    for (int c = 0; c < 3; ++c) CHECK(out.vertices[3 * u + c] == Approx(want[c]).margin(1e-12));
  }
}

TEST_CASE("MANO: a finger joint turns its vertices and its children about itself", "[optim]") {
  const ManoModel m = synthetic_mano(48, 3, false);
  ManoParams p;
  p.flat_hand_mean = true;
  // Joint 5 (second joint of the second finger, parent 4, child 6): hand_pose slot 4.
  const Eigen::Vector3d w(0.0, 0.9, 0.2);
  for (int c = 0; c < 3; ++c) p.hand_pose[3 * 4 + c] = w[c];
  const ManoOutput out = mano_forward(m, p);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  const Eigen::Vector3d pivot = joint_of(m, m.v_template, 5);
  for (std::size_t u = 0; u < m.vertex_count(); ++u) {
    const int j = int(u % 16);
    const bool moves = j == 5 || j == 6;
    const Eigen::Vector3d v = at(m.v_template, u);
    const Eigen::Vector3d want = moves ? Eigen::Vector3d(R * (v - pivot) + pivot) : v;
    INFO("vertex " << u << " on joint " << j);
    for (int c = 0; c < 3; ++c) CHECK(out.vertices[3 * u + c] == Approx(want[c]).margin(1e-12));
  }
}

TEST_CASE("MANO: pose blend shapes, PCA poses and the mean hand", "[optim]") {
  const ManoModel m = synthetic_mano(40, 4, true);
  ManoParams full;
  full.flat_hand_mean = true;
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0, 0.3);
  for (double& x : full.hand_pose) x = n(rng);
  // Vertices on the root joint move only by the pose blend shapes: sum_k P_k (R_j - I)_k.
  const ManoOutput out = mano_forward(m, full);
  std::vector<double> feature;
  for (int j = 0; j < 15; ++j) {
    const Eigen::Vector3d w(full.hand_pose[3 * j], full.hand_pose[3 * j + 1],
                            full.hand_pose[3 * j + 2]);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) feature.push_back(R(a, b) - (a == b ? 1 : 0));
  }
  for (std::size_t u = 0; u < m.vertex_count(); u += 16) {  // u % 16 == 0: the root joint
    for (int c = 0; c < 3; ++c) {
      double want = m.v_template[3 * u + c];
      for (int k = 0; k < 135; ++k) want += m.posedirs[(3 * u + c) * 135 + k] * feature[k];
      CHECK(out.vertices[3 * u + c] == Approx(want).margin(1e-12));
    }
  }
  // PCA coefficients are a linear map into the full pose; the mean is added unless flat.
  ManoParams pca;
  pca.pca = true;
  pca.hand_pose = {0.5, -0.2, 0.1, 0.3, 0.0, 0.2};
  const auto full_pose = mano_full_hand_pose(m, pca);
  ManoParams same;
  same.flat_hand_mean = true;
  same.hand_pose = full_pose;
  for (int i = 0; i < 45; ++i) {
    double want = m.hands_mean[i];
    for (std::size_t c = 0; c < pca.hand_pose.size(); ++c)
      want += pca.hand_pose[c] * m.hands_components[c * 45 + i];
    CHECK(full_pose[i] == Approx(want).margin(1e-12));
  }
  const auto a = mano_forward(m, pca).vertices, b = mano_forward(m, same).vertices;
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == Approx(b[i]).margin(1e-12));
  pca.hand_pose.assign(46, 0.0);
  CHECK_THROWS(mano_full_hand_pose(m, pca));
}

// Only with the real model, which cannot be shipped: convert MANO_RIGHT.pkl with
// scripts/mano_to_npz.py, then run COPVK_MANO_MODEL=right.npz copvk_tests "[.mano]".
TEST_CASE("MANO: the real model, where the user points to one", "[.mano]") {
  const char* path = std::getenv("COPVK_MANO_MODEL");
  if (!path) FAIL("set COPVK_MANO_MODEL to a model converted by scripts/mano_to_npz.py");
  const ManoModel m = io::load_mano_npz(path);
  CHECK(m.vertex_count() == 778);
  CHECK(m.faces.size() == 1538 * 3);
  ManoParams flat;
  flat.flat_hand_mean = true;
  const ManoOutput rest = mano_forward(m, flat);
  double extent = 0;
  for (std::size_t u = 0; u < m.vertex_count(); ++u) {
    for (int c = 0; c < 3; ++c)
      CHECK(rest.vertices[3 * u + c] == Approx(m.v_template[3 * u + c]).margin(1e-12));
    extent = std::max(extent, (at(rest.vertices, u) - at(rest.joints, 0)).norm());
  }
  CHECK(extent > 0.12);  // an adult hand, wrist to fingertip, in metres
  CHECK(extent < 0.25);
}
