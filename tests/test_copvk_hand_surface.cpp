// copvk's own hand as a surface: a closed oriented genus-0 mesh that stays free of
// self-intersections over the named and random poses, with unit outward normals.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <map>
#include <random>

#include "support/copvk_hand_fixture.h"
#include "support/mesh_intersection.h"

using namespace copvk;
using namespace copvk::test;

namespace {

using Vec3 = Eigen::Vector3d;

std::size_t self_intersections(const HandMesh& mesh) {
  return test::self_intersections({mesh.vertices, mesh.faces});
}

double winding_number(const HandMesh& mesh, const Vec3& p) {
  return test::winding_number({mesh.vertices, mesh.faces}, p);
}

}  // namespace

TEST_CASE("copvk hand: a closed, oriented, genus-0 2-manifold of about 800 vertices", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const std::size_t V = m.vertex_count(), F = m.faces.size() / 3;
  CHECK(V >= 700);
  CHECK(V <= 900);
  REQUIRE(m.faces.size() % 3 == 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> faces_at(V, 0);
  for (std::size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = m.faces[3 * f + k], b = m.faces[3 * f + (k + 1) % 3];
      REQUIRE(a < V);
      ++directed[{a, b}];
      ++faces_at[a];
    }
  std::size_t unpaired = 0;
  for (const auto& [edge, n] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++unpaired;
  }
  CHECK(unpaired == 0);
  const std::size_t E = directed.size() / 2;
  CHECK(long(V) - long(E) + long(F) == 2);
  CHECK(std::count(faces_at.begin(), faces_at.end(), 0) == 0);

  // Every vertex's faces form one fan (no pinched vertices).
  std::size_t pinched = 0;
  for (std::uint32_t v = 0; v < V; ++v) {
    std::map<std::uint32_t, std::uint32_t> next;
    for (std::size_t f = 0; f < F; ++f)
      for (int k = 0; k < 3; ++k)
        if (m.faces[3 * f + k] == v)
          next[m.faces[3 * f + (k + 1) % 3]] = m.faces[3 * f + (k + 2) % 3];
    std::uint32_t at = next.begin()->first;
    int steps = 0;
    do {
      at = next.count(at) ? next[at] : V;
      ++steps;
    } while (at != next.begin()->first && at != V && steps <= faces_at[v]);
    if (steps != faces_at[v] || at == V) ++pinched;
  }
  CHECK(pinched == 0);

  double smallest_area = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < F; ++f) {
    const Triangle t = triangle(m.rest_vertices, m.faces, f);
    smallest_area = std::min(smallest_area, 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm());
  }
  CHECK(smallest_area > 1e-7);  // 0.1 mm^2
}

TEST_CASE("copvk hand: outward orientation for both sides", "[hand]") {
  const double right = signed_volume(right_hand().rest_vertices, right_hand().faces);
  const double left = signed_volume(left_hand().rest_vertices, left_hand().faces);
  CHECK(right > 0.0002);  // 200 ml
  CHECK(left == Approx(right).epsilon(1e-12));
}

TEST_CASE("copvk hand: no self-intersection at rest, in the grasps and in random poses", "[hand]") {
  const CopvkHandModel& m = right_hand();
  CHECK(self_intersections(rest_mesh(m)) == 0);
  CHECK(self_intersections(pose_copvk_hand(m, copvk_hand_pose_open())) == 0);
  for (double closure : {0.0, 0.5, 1.0}) {
    INFO("power grasp closure " << closure);
    CHECK(self_intersections(pose_copvk_hand(m, copvk_hand_pose_power_grasp(closure))) == 0);
  }
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    INFO("random pose " << k);
    CHECK(self_intersections(pose_copvk_hand(m, random_pose(m, rng, 0.6))) == 0);
  }
}

TEST_CASE("copvk hand: the intersection test finds crossing and touching triangles", "[hand]") {
  const Triangle a = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  CHECK(triangles_intersect(a, {Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.1, 1)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(2, 2, -1), Vec3(2, 2, 1), Vec3(3, 1, 1)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(0, 0, 0.1), Vec3(1, 0, 0.1), Vec3(0, 1, 0.2)}));
  CHECK(triangles_intersect(a, {Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0), Vec3(1.5, 0, 0)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(2, 1, 0)}));
  // An index finger folded back on itself at the PIP, far past its limit, is found.
  std::vector<double> theta(45, 0.0);
  theta[4] = 3.0;
  CHECK(self_intersections(pose_copvk_hand(right_hand(), theta)) > 0);
}

TEST_CASE("copvk hand: normals are unit and point outward", "[hand]") {
  const CopvkHandModel& m = right_hand();
  for (const HandMesh& mesh : {rest_mesh(m), pose_copvk_hand(m, copvk_hand_pose_power_grasp(1.0)),
                               rest_mesh(left_hand())}) {
    REQUIRE(mesh.normals.size() == mesh.vertices.size());
    std::size_t wrong = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const Vec3 n = normal(mesh, v), p = point(mesh.vertices, v);
      CHECK(std::abs(n.norm() - 1) < 1e-5);
      // Just outside along the normal the winding number is 0, just inside it is 1.
      const bool outward =
          winding_number(mesh, p + 5e-4 * n) < 0.5 && winding_number(mesh, p - 5e-4 * n) > 0.5;
      wrong += !outward;
    }
    CHECK(wrong == 0);
  }
}
