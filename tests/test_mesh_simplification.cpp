// The coarse stage's simplified mesh: a subset of the original vertices with their normals,
// close to the original surface, fewer faces; the error bound and bad input.
#include <catch2/catch.hpp>

#include <algorithm>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_distance.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/geometry/mesh_simplification.h"
#include "synth/objects.h"

using namespace copvk;

namespace {

ObjectMesh generated(const char* category) {
  const io::TriangleMesh m = synth::generated_object(category);
  return {m.vertices, m.faces, angle_weighted_normals(m.vertices, m.faces)};
}

double extent(const std::vector<float>& v) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (std::size_t i = 0; i < v.size(); i += 3)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(v[i + a]));
      hi[a] = std::max(hi[a], double(v[i + a]));
    }
  return (hi - lo).maxCoeff();
}

}  // namespace

TEST_CASE("a simplified mesh keeps original vertices, their normals and the surface", "[optim]") {
  for (const char* category : {"mug", "bowl"}) {
    INFO(category);
    const ObjectMesh full = generated(category);
    const std::size_t faces = full.faces.size() / 3, vertices = full.vertices.size() / 3;
    const SimplifiedMesh s = simplified_mesh(full, 0.25, 0.02);
    const std::size_t kept_faces = s.mesh.faces.size() / 3, kept = s.mesh.vertices.size() / 3;
    INFO(faces << " -> " << kept_faces << " faces, error " << s.error);
    CHECK(kept_faces * 2 < faces);
    CHECK(kept_faces > 0);
    CHECK(s.error <= 0.02);
    REQUIRE(s.mesh.normals.size() == s.mesh.vertices.size());
    for (std::uint32_t i : s.mesh.faces) REQUIRE(i < kept);

    // Every kept vertex is an original one, in the original order, with its normal.
    std::size_t from = 0;
    for (std::size_t v = 0; v < kept; ++v) {
      while (from < vertices &&
             !std::equal(full.vertices.begin() + 3 * from, full.vertices.begin() + 3 * from + 3,
                         s.mesh.vertices.begin() + 3 * v))
        ++from;
      REQUIRE(from < vertices);
      CHECK(std::equal(full.normals.begin() + 3 * from, full.normals.begin() + 3 * from + 3,
                       s.mesh.normals.begin() + 3 * v));
      ++from;
    }

    // The original vertices stay near the simplified surface.
    const std::vector<double> coarse(s.mesh.vertices.begin(), s.mesh.vertices.end());
    const MeshDistance to_coarse(coarse, s.mesh.faces);
    double farthest = 0;
    for (std::size_t v = 0; v < vertices; ++v)
      farthest = std::max(
          farthest, to_coarse.unsigned_distance(Eigen::Vector3d(
                        full.vertices[3 * v], full.vertices[3 * v + 1], full.vertices[3 * v + 2])));
    CHECK(farthest <= 2 * 0.02 * extent(full.vertices));
  }
}

TEST_CASE("mesh simplification stops at its error bound and leaves a full fraction alone",
          "[optim]") {
  const ObjectMesh full = generated("mug");
  const SimplifiedMesh same = simplified_mesh(full, 1.0, 0.02);
  CHECK(same.mesh.faces == full.faces);
  CHECK(same.mesh.vertices == full.vertices);
  CHECK(same.error == 0);
  const SimplifiedMesh strict = simplified_mesh(full, 0.25, 1e-4);
  const SimplifiedMesh loose = simplified_mesh(full, 0.25, 0.02);
  CHECK(strict.error <= 1e-4);
  CHECK(strict.mesh.faces.size() > loose.mesh.faces.size());
}

TEST_CASE("mesh simplification rejects bad fractions, bounds, faces and normals",
          "[optim][errors]") {
  ObjectMesh full = generated("bowl");
  CHECK_THROWS_WITH(simplified_mesh(full, 0.0, 0.02),
                    Catch::Contains("face fraction") && Catch::Contains("above 0"));
  CHECK_THROWS_WITH(simplified_mesh(full, 0.25, -1.0),
                    Catch::Contains("error bound") && Catch::Contains(">= 0"));
  ObjectMesh broken = full;
  broken.faces[7] = static_cast<std::uint32_t>(full.vertices.size() / 3);
  CHECK_THROWS_WITH(simplified_mesh(broken, 0.25, 0.02),
                    Catch::Contains("face 2 refers to vertex"));
  full.normals.resize(full.normals.size() - 3);
  CHECK_THROWS_WITH(simplified_mesh(full, 0.25, 0.02),
                    Catch::Contains("normals for") && Catch::Contains("one per vertex"));
}
