#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/pose/pose_gradients.h"
#include "copvk/optim/pose/rotation_6d.h"
#include "reference/geometry_reference.h"
#include "support/scenes.h"

using namespace copvk;

TEST_CASE("6D rotations: Gram-Schmidt round trip and the gradient against finite differences",
          "[optim]") {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Rotation6d a;
    for (int i = 0; i < 6; ++i) a[i] = n(rng);
    const Eigen::Matrix3d R = rotation_from_6d(a);
    CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(R.determinant() == Approx(1.0));
    CHECK((rotation_from_6d(rotation_to_6d(R)) - R).norm() < 1e-12);
    Eigen::Matrix3d G;  // L = sum G_ij R_ij
    for (int i = 0; i < 9; ++i) G(i / 3, i % 3) = n(rng);
    const Rotation6d analytic = rotation_6d_gradient(a, G);
    for (int i = 0; i < 6; ++i) {
      Rotation6d plus = a, minus = a;
      plus[i] += 1e-6;
      minus[i] -= 1e-6;
      const double fd = ((G.array() * rotation_from_6d(plus).array()).sum() -
                         (G.array() * rotation_from_6d(minus).array()).sum()) /
                        2e-6;
      CHECK(analytic[i] == Approx(fd).margin(1e-7).epsilon(1e-6));
    }
  }
}

TEST_CASE("angle-weighted normals of a closed ball point outwards", "[optim]") {
  test::Mesh ball = test::icosphere(2);
  const auto normals = angle_weighted_normals(ball.vertices, ball.faces);
  for (std::size_t v = 0; v < ball.vertex_count(); ++v) {
    const Eigen::Vector3d p(ball.vertices[3 * v], ball.vertices[3 * v + 1],
                            ball.vertices[3 * v + 2]);
    const Eigen::Vector3d nrm(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
    REQUIRE(nrm.norm() == Approx(1.0));
    CHECK(nrm.dot(p.normalized()) > 0.99);
  }
}

TEST_CASE("pose gradients chained from vertex gradients match finite differences of the pose",
          "[optim]") {
  // The reference energies of one frame pair as functions of (R, t, s) of pose 0.
  test::Mesh ball = test::icosphere(1, 0.03f);
  const auto normals = angle_weighted_normals(ball.vertices, ball.faces);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 1);
  reference::GeometryScene scene;
  scene.inits = 1;
  scene.frames = 2;
  scene.vertices = ball.vertex_count();
  scene.region_offsets = {0, 3, 6, 9, 12, 15};
  scene.fingertip_regions = 5;
  scene.frame_weights = {300, 400};
  for (int i = 0; i < 2 * 15; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * 0.04;
    Eigen::Vector3d m = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    for (int c = 0; c < 3; ++c) {
      scene.contacts.push_back(p[c]);
      scene.contact_normals.push_back(m[c]);
    }
  }
  Rotation6d a;
  for (int i = 0; i < 6; ++i) a[i] = n(rng);
  const Eigen::Vector3d t0(0.002, -0.003, 0.001);
  const double s0 = 1.1;
  const std::array<float, 16> pose1 = {1, 0, 0, 0.001f, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  auto energy = [&](const Rotation6d& rot, const Eigen::Vector3d& t, double s,
                    std::vector<std::array<float, 16>>* poses = nullptr) {
    const Eigen::Matrix3d R = rotation_from_6d(rot);
    auto sc = scene;
    sc.posed.clear();
    sc.posed_normals.clear();
    for (int f = 0; f < 2; ++f) {
      Eigen::Matrix3d Rf = R;
      Eigen::Vector3d tf = t;
      double sf = s;
      if (f == 1) {
        Rf.setIdentity();
        tf = Eigen::Vector3d(pose1[3], pose1[7], pose1[11]);
      }
      for (std::size_t v = 0; v < sc.vertices; ++v) {
        const Eigen::Vector3d p(ball.vertices[3 * v], ball.vertices[3 * v + 1],
                                ball.vertices[3 * v + 2]);
        const Eigen::Vector3d q = Rf * (sf * p) + tf;
        const Eigen::Vector3d nn =
            Rf * Eigen::Vector3d(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
        for (int c = 0; c < 3; ++c) {
          sc.posed.push_back(q[c]);
          sc.posed_normals.push_back(nn[c]);
        }
      }
    }
    if (poses) {
      std::array<float, 16> p0{};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) p0[4 * i + j] = float(R(i, j));
        p0[4 * i + 3] = float(t[i]);
      }
      p0[15] = 1;
      *poses = {p0, pose1};
    }
    return std::pair{reference::geometry_energies(sc), sc};
  };
  std::vector<std::array<float, 16>> poses;
  auto [value, posed_scene] = energy(a, t0, s0, &poses);
  // All three terms' vertex gradients, and E_pull's normal gradients as sparse entries.
  std::vector<float> grad(value.grad_stable_grasp.size());
  std::vector<GeometryResult::NormalGradient> grad_normals;
  for (std::size_t i = 0; i < grad.size(); ++i)
    grad[i] = float(value.grad_stable_grasp[i] + value.grad_push[i] + value.grad_pull[i]);
  for (std::size_t i = 0; i < value.grad_pull_normals.size(); i += 3)
    if (value.grad_pull_normals[i] != 0 || value.grad_pull_normals[i + 1] != 0 ||
        value.grad_pull_normals[i + 2] != 0)
      grad_normals.push_back(
          {std::uint32_t(i / 3 / scene.vertices),
           std::uint32_t(i / 3 % scene.vertices),
           {float(value.grad_pull_normals[i]), float(value.grad_pull_normals[i + 1]),
            float(value.grad_pull_normals[i + 2])}});
  REQUIRE(!grad_normals.empty());
  const std::vector<float> scales = {float(s0), float(s0)};
  const auto chained = chain_to_poses(ball.vertices, normals, poses, scales, grad, grad_normals);
  auto total = [](const reference::GeometryValue& g) {
    return g.stable_grasp[0] + g.push[0] + g.pull[0];
  };
  const double h = 1e-7;
  const Rotation6d ga = rotation_6d_gradient(a, chained[0].rotation);
  for (int i = 0; i < 6; ++i) {
    Rotation6d plus = a, minus = a;
    plus[i] += h;
    minus[i] -= h;
    const double fd =
        (total(energy(plus, t0, s0).first) - total(energy(minus, t0, s0).first)) / (2 * h);
    INFO("rotation parameter " << i);
    CHECK(ga[i] == Approx(fd).epsilon(1e-4).margin(1e-4));
  }
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d plus = t0, minus = t0;
    plus[i] += h;
    minus[i] -= h;
    const double fd =
        (total(energy(a, plus, s0).first) - total(energy(a, minus, s0).first)) / (2 * h);
    INFO("translation " << i);
    CHECK(chained[0].translation[i] == Approx(fd).epsilon(1e-4).margin(1e-4));
  }
  const double fd_s =
      (total(energy(a, t0, s0 + h).first) - total(energy(a, t0, s0 - h).first)) / (2 * h);
  // The scale is shared by both frames' poses: dE/ds is the sum of their shares.
  CHECK(chained[0].scale + chained[1].scale == Approx(fd_s).epsilon(1e-4).margin(1e-4));
}

TEST_CASE("camera-frame gradients rotate into the hand frame", "[optim]") {
  const Eigen::Matrix3d A =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::array<float, 16> T{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T[4 * i + j] = float(A(i, j));
  T[3] = 5;
  T[15] = 1;
  const std::vector<float> g_cam = {1, 2, 3, -1, 0, 4};
  std::vector<float> out(6, 1.0f);
  add_camera_gradients(T, g_cam, out);
  for (int v = 0; v < 2; ++v) {
    const Eigen::Vector3d expected =
        A.transpose() * Eigen::Vector3d(g_cam[3 * v], g_cam[3 * v + 1], g_cam[3 * v + 2]);
    for (int c = 0; c < 3; ++c) CHECK(out[3 * v + c] == Approx(1.0 + expected[c]).epsilon(1e-6));
  }
}
