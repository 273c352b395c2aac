// HOMan's temporal smoothness: the closed form against the direct mean over vertices, its
// gradient against central differences, and zero for an object that keeps still in the camera.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "copvk/optim/geometry/row_major.h"
#include "copvk/optim/solver/temporal_smoothness.h"

using namespace copvk;

namespace {

struct Case {
  std::vector<float> vertices;
  TemporalSmoothness smoothness;
  std::vector<std::array<float, 16>> poses;
  double scale = 1.3;
};

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.2;
  return T;
}

Case random_case(std::uint32_t seed, std::size_t T) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.08f);
  Case c;
  for (int i = 0; i < 3 * 40; ++i) c.vertices.push_back(u(rng));
  c.smoothness.weight = 7;
  c.smoothness.moments = vertex_moments(c.vertices);
  for (std::size_t t = 0; t < T; ++t) {
    c.smoothness.camera_from_frame.push_back(random_pose(rng));
    c.poses.push_back(row_major(random_pose(rng)));
  }
  return c;
}

double direct(const Case& c, const std::vector<std::array<float, 16>>& poses, double s) {
  const std::size_t V = c.vertices.size() / 3;
  double sum = 0;
  for (std::size_t t = 1; t < poses.size(); ++t) {
    for (std::size_t i = 0; i < V; ++i) {
      const Eigen::Vector4d v(s * c.vertices[3 * i], s * c.vertices[3 * i + 1],
                              s * c.vertices[3 * i + 2], 1);
      Eigen::Vector3d at[2];
      for (int k = 0; k < 2; ++k) {
        const auto& m = poses[t - 1 + k];
        Eigen::Matrix4d P;
        for (int r = 0; r < 4; ++r)
          for (int q = 0; q < 4; ++q) P(r, q) = m[std::size_t(4 * r + q)];
        at[k] = (c.smoothness.camera_from_frame[t - 1 + k].matrix() * P * v).head<3>();
      }
      sum += (at[1] - at[0]).squaredNorm() / double(V);
    }
  }
  return c.smoothness.weight * sum;
}

double energy(const Case& c, const std::vector<std::array<float, 16>>& poses, double s) {
  std::vector<PoseGradient> g(poses.size());
  return add_temporal_smoothness(c.smoothness, poses, s, g);
}

}  // namespace

TEST_CASE("temporal smoothness: the closed form is the mean over vertices", "[solver]") {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Case c = random_case(seed, 5);
    const double e = energy(c, c.poses, c.scale);
    REQUIRE(e > 0);
    CHECK(e == Approx(direct(c, c.poses, c.scale)).epsilon(1e-9));
  }
  const Case one = random_case(4, 1);
  CHECK(energy(one, one.poses, one.scale) == 0);
}

TEST_CASE("temporal smoothness: gradients match central differences", "[solver]") {
  const Case c = random_case(9, 4);
  std::vector<PoseGradient> g(c.poses.size());
  add_temporal_smoothness(c.smoothness, c.poses, c.scale, g);
  // The energy is quadratic in the pose entries, so central differences are exact but for
  // rounding at any step.
  const float h = 1.0f / 64;
  for (std::size_t t = 0; t < c.poses.size(); ++t) {
    for (int r = 0; r < 3; ++r) {
      for (int q = 0; q < 4; ++q) {
        auto plus = c.poses, minus = c.poses;
        plus[t][std::size_t(4 * r + q)] += h;
        minus[t][std::size_t(4 * r + q)] -= h;
        const double fd = (energy(c, plus, c.scale) - energy(c, minus, c.scale)) / double(2 * h);
        const double analytic = q < 3 ? g[t].rotation(r, q) : g[t].translation(r);
        CHECK(analytic == Approx(fd).epsilon(1e-4).margin(1e-6));
      }
    }
  }
  double scale_grad = 0;
  for (const PoseGradient& p : g) scale_grad += p.scale;
  const double hs = 1e-4;
  const double fd =
      (energy(c, c.poses, c.scale + hs) - energy(c, c.poses, c.scale - hs)) / (2 * hs);
  CHECK(scale_grad == Approx(fd).epsilon(1e-6));
}

TEST_CASE("temporal smoothness: an object still in the camera costs nothing", "[solver]") {
  Case c = random_case(5, 6);
  // T_frame_from_object = C^-1 X: the same camera-frame pose X in every frame.
  std::mt19937 rng(11);
  const Eigen::Isometry3d X = random_pose(rng);
  for (std::size_t t = 0; t < c.poses.size(); ++t)
    c.poses[t] = row_major(c.smoothness.camera_from_frame[t].inverse() * X);
  std::vector<PoseGradient> g(c.poses.size());
  CHECK(add_temporal_smoothness(c.smoothness, c.poses, c.scale, g) == Approx(0).margin(1e-10));
  for (const PoseGradient& p : g) CHECK(p.translation.norm() < 1e-5);
}
