// The resting poses of a mesh from its geometry alone: a box's six faces, a cylinder's caps and
// its one rolling side, the generated categories standing on their bottoms, and the same poses
// whatever frame the mesh is given in.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <numeric>

#include "copvk/optim/geometry/resting_poses.h"
#include "synth/objects.h"

using namespace copvk;

namespace {

struct Mesh {
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
};

// A closed box a x b x c centred on `centre`, outward-wound.
Mesh box(double a, double b, double c, const Eigen::Vector3d& centre = {0, 0, 0}) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    for (const double x : {centre.x() + ((i & 1) ? a : -a) / 2, centre.y() + ((i & 2) ? b : -b) / 2,
                           centre.z() + ((i & 4) ? c : -c) / 2})
      m.vertices.push_back(float(x));
  m.faces = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
             2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

// A closed n-gon prism of radius r from z = 0 to z = h.
Mesh prism(std::uint32_t n, double r, double h) {
  Mesh m;
  for (std::uint32_t ring = 0; ring < 2; ++ring)
    for (std::uint32_t i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      m.vertices.insert(m.vertices.end(),
                        {float(r * std::cos(a)), float(r * std::sin(a)), float(ring * h)});
    }
  m.vertices.insert(m.vertices.end(), {0, 0, 0, 0, 0, float(h)});
  const std::uint32_t bottom = 2 * n, top = 2 * n + 1;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    m.faces.insert(m.faces.end(), {i, j, n + j, i, n + j, n + i, bottom, j, i, top, n + i, n + j});
  }
  return m;
}

Mesh turned(const Mesh& m, const Eigen::Matrix3d& R) {
  Mesh out = m;
  for (std::size_t i = 0; i < m.vertices.size(); i += 3) {
    const Eigen::Vector3d p =
        R * Eigen::Vector3d(m.vertices[i], m.vertices[i + 1], m.vertices[i + 2]);
    for (int c = 0; c < 3; ++c) out.vertices[i + c] = float(p[c]);
  }
  return out;
}

double total(const std::vector<RestingPose>& poses) {
  return std::accumulate(poses.begin(), poses.end(), 0.0,
                         [](double s, const RestingPose& p) { return s + p.probability; });
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

TEST_CASE("centre of mass of closed solids and of an open sheet", "[geometry]") {
  const Mesh b = box(0.2, 0.1, 0.05, {0.3, -0.1, 0.02});
  CHECK((centre_of_mass(b.vertices, b.faces) - Eigen::Vector3d(0.3, -0.1, 0.02)).norm() < 1e-6);
  // A square pyramid of height 1: its centroid is at a quarter of the height, its vertex mean at
  // a fifth.
  const std::vector<float> pyramid = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0, 0, 0, 1};
  const std::vector<std::uint32_t> pyramid_faces = {0, 2, 1, 0, 3, 2, 0, 1, 4,
                                                    1, 2, 4, 2, 3, 4, 3, 0, 4};
  CHECK((centre_of_mass(pyramid, pyramid_faces) - Eigen::Vector3d(0, 0, 0.25)).norm() < 1e-6);
  // One open square: no volume, the area centroid.
  const std::vector<float> sheet = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<std::uint32_t> faces = {0, 1, 2, 0, 2, 3};
  CHECK((centre_of_mass(sheet, faces) - Eigen::Vector3d(0.5, 0.5, 0)).norm() < 1e-6);
}

TEST_CASE("a box rests on its six faces, the broad ones most often", "[geometry]") {
  const Mesh b = box(0.12, 0.08, 0.05);
  const auto poses = resting_poses(b.vertices, b.faces);
  REQUIRE(poses.size() == 6);
  CHECK(std::abs(total(poses) - 1) < 1e-9);
  for (const RestingPose& p : poses) {
    const Eigen::Vector3d a = p.down.cwiseAbs();
    CHECK(a.maxCoeff() > 1 - 1e-9);  // exactly a face normal after refinement
  }
  // The 0.12 x 0.08 faces (down = -+z, height 0.025) first, then 0.12 x 0.05, then 0.08 x 0.05.
  for (int i : {0, 1}) {
    CHECK(std::abs(std::abs(poses[i].down.z()) - 1) < 1e-9);
    CHECK(std::abs(poses[i].height - 0.025) < 1e-6);
  }
  for (int i : {2, 3}) CHECK(std::abs(std::abs(poses[i].down.y()) - 1) < 1e-9);
  for (int i : {4, 5}) CHECK(std::abs(std::abs(poses[i].down.x()) - 1) < 1e-9);
  CHECK(poses[1].probability > poses[2].probability + 0.05);
  CHECK(poses[3].probability > poses[4].probability + 0.02);
}

TEST_CASE("a cylinder stands on its caps or lies on its one rolling side", "[geometry]") {
  const Mesh c = prism(24, 0.03, 0.12);
  const auto poses = resting_poses(c.vertices, c.faces);
  REQUIRE(poses.size() == 3);
  CHECK(std::abs(total(poses) - 1) < 1e-9);
  // Lying down is most likely for a tall one; the caps are the other two.
  CHECK(std::abs(poses[0].down.z()) < 1e-6);
  for (int i : {1, 2}) CHECK(std::abs(std::abs(poses[i].down.z()) - 1) < 1e-9);
  CHECK(std::abs(poses[1].probability - poses[2].probability) < 0.02);
}

TEST_CASE("the generator's objects stand on their bottoms", "[geometry]") {
  for (const char* category : {"mug", "cup", "bowl", "plate", "pan", "glass", "can"}) {
    INFO(category);
    const io::TriangleMesh m = synth::generated_object(category);
    std::vector<float> v(m.vertices.begin(), m.vertices.end());
    const auto poses = resting_poses(v, m.faces);
    REQUIRE(!poses.empty());
    // Upright (down = -z) is one of the likely ones: among the first four, above 3 % (a tall
    // can or glass dropped at random lands on its side nine times in ten).
    bool upright = false;
    for (std::size_t i = 0; i < std::min<std::size_t>(4, poses.size()); ++i)
      upright |=
          angle(poses[i].down, -Eigen::Vector3d::UnitZ()) < 0.02 && poses[i].probability > 0.03;
    CHECK(upright);
  }
}

TEST_CASE("resting poses turn with the mesh's frame", "[geometry]") {
  const Mesh b = box(0.12, 0.08, 0.05, {0.01, 0.02, -0.03});
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const auto a = resting_poses(b.vertices, b.faces);
  const Mesh t = turned(b, R);
  const auto r = resting_poses(t.vertices, t.faces);
  REQUIRE(a.size() == r.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Each pose of the turned box is the turned pose of some pose of the box, as likely.
    bool found = false;
    for (std::size_t j = 0; j < r.size(); ++j)
      if (angle(R * a[i].down, r[j].down) < 1e-6) {
        found = true;
        CHECK(std::abs(a[i].probability - r[j].probability) < 0.04);  // sampled differently
        CHECK(std::abs(a[i].height - r[j].height) < 1e-6);
      }
    CHECK(found);
  }
}
