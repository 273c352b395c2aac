// Point-to-mesh distances, the inside test and the rigid fit the generator and the metrics use.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <limits>
#include <random>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/kabsch.h"
#include "copvk/optim/geometry/mesh_distance.h"
#include "support/scenes.h"

namespace {

std::vector<double> as_double(const std::vector<float>& v) { return {v.begin(), v.end()}; }

Eigen::Vector3d random_point(std::mt19937& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST_CASE("closest point on a triangle is no farther than any sampled point of it", "[distance]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a = random_point(rng, 1), b = random_point(rng, 1),
                          c = random_point(rng, 1);
    const Eigen::Vector3d p = random_point(rng, 2);
    const Eigen::Vector3d q = copvk::closest_point_on_triangle(p, a, b, c);
    double sampled = 1e9;
    constexpr int N = 120;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j) {
        const Eigen::Vector3d s = a + (b - a) * (double(i) / N) + (c - a) * (double(j) / N);
        sampled = std::min(sampled, (s - p).norm());
      }
    const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
    REQUIRE((q - p).norm() <= sampled + 1e-12);
    REQUIRE((q - p).norm() >= sampled - longest / N);
    // q lies on the triangle's plane.
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    REQUIRE(std::abs(n.dot(q - a)) < 1e-9);
  }
}

TEST_CASE("the hierarchy's distances are the brute-force minimum over the triangles",
          "[distance]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> size(0.001, 0.3);
  std::vector<double> vertices;
  std::vector<std::uint32_t> faces;
  for (std::uint32_t t = 0; t < 700; ++t) {  // a soup of triangles of very different sizes
    const Eigen::Vector3d at = random_point(rng, 1);
    const double s = size(rng);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d v = at + s * random_point(rng, 1);
      vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
      faces.push_back(3 * t + i);
    }
  }
  const copvk::MeshDistance mesh(vertices, faces);
  const auto vertex = [&](std::uint32_t i) {
    return Eigen::Vector3d(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
  };
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3d p = random_point(rng, 1.5);
    double brute = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < faces.size(); f += 3)
      brute =
          std::min(brute, (copvk::closest_point_on_triangle(
                               p, vertex(faces[f]), vertex(faces[f + 1]), vertex(faces[f + 2])) -
                           p)
                              .squaredNorm());
    brute = std::sqrt(brute);
    Eigen::Vector3d closest;
    REQUIRE(mesh.unsigned_distance(p, &closest) == brute);
    REQUIRE((closest - p).norm() == Approx(brute).epsilon(1e-12));
    for (double scale : {0.5, 0.999, 1.001, 2.0})
      REQUIRE(mesh.near_surface(p, scale * brute) == (scale >= 1));
  }
}

TEST_CASE("signed distance and winding number of a closed sphere", "[distance]") {
  const auto sphere = copvk::test::icosphere(3, 1.0f);
  const auto vertices = as_double(sphere.vertices);
  const copvk::MeshDistance mesh(vertices, sphere.faces);
  std::mt19937 rng(5);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d p = random_point(rng, 1.6);
    const double r = p.norm();
    const double sd = mesh.signed_distance(p);
    // The level-3 icosphere lies within 0.005 of the unit sphere.
    REQUIRE(sd == Approx(r - 1).margin(0.006));
    if (std::abs(r - 1) > 0.01) {
      REQUIRE(mesh.inside(p) == (r < 1));
      REQUIRE(mesh.winding_number(p) == Approx(r < 1 ? 1.0 : 0.0).margin(1e-9));
      inside += r < 1;
    }
    for (double threshold : {0.0, 0.05, 0.2})
      if (std::abs(sd - threshold) > 1e-9) REQUIRE(mesh.within(p, threshold) == (sd <= threshold));
  }
  REQUIRE(inside > 30);
}

TEST_CASE("an open mesh: inside where the winding number passes 1/2", "[distance]") {
  auto sphere = copvk::test::icosphere(3, 1.0f);
  const auto vertices = as_double(sphere.vertices);
  std::vector<std::uint32_t> lower;  // faces entirely below z = 0: a bowl open at the top
  for (std::size_t f = 0; f < sphere.faces.size(); f += 3) {
    bool below = true;
    for (int i = 0; i < 3; ++i) below &= sphere.vertices[3 * sphere.faces[f + i] + 2] < 1e-6f;
    if (below) lower.insert(lower.end(), sphere.faces.begin() + f, sphere.faces.begin() + f + 3);
  }
  const copvk::MeshDistance bowl(vertices, lower);
  const double in_bowl = bowl.winding_number({0, 0, -0.2}),
               above = bowl.winding_number({0, 0, 0.2});
  REQUIRE(in_bowl > 0.5);
  REQUIRE(in_bowl < 0.9);  // not fully enclosed
  REQUIRE(bowl.inside({0, 0, -0.2}));
  REQUIRE(above > 0.1);
  REQUIRE(above < 0.5);
  REQUIRE_FALSE(bowl.inside({0, 0, 0.2}));
}

TEST_CASE("fit_rigid recovers a rigid transform and never returns a reflection", "[distance]") {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    const Eigen::Vector4d q = Eigen::Vector4d::Random().normalized();
    T.topLeftCorner<3, 3>() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
    T.topRightCorner<3, 1>() = random_point(rng, 1);
    std::vector<Eigen::Vector3d> from, to, mirrored;
    for (int i = 0; i < 6; ++i) {
      from.push_back(random_point(rng, 0.1));
      to.push_back((T * from.back().homogeneous()).head<3>());
      mirrored.push_back({-from.back().x(), from.back().y(), from.back().z()});
    }
    REQUIRE((copvk::fit_rigid(from, to) - T).cwiseAbs().maxCoeff() < 1e-10);
    const Eigen::Matrix4d M = copvk::fit_rigid(from, mirrored);
    REQUIRE(M.topLeftCorner<3, 3>().determinant() == Approx(1.0));
  }
  std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  REQUIRE_THROWS_MATCHES(copvk::fit_rigid(line, line), copvk::Error,
                         Catch::Predicate<copvk::Error>([](const copvk::Error& e) {
                           return e.kind() == copvk::ErrorKind::InvalidInput;
                         }));
}
