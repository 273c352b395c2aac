#pragma once
// Meshes and views for renderer tests.
#include <cstdint>
#include <random>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"
#include "reference/soft_silhouette_reference.h"

namespace copvk::test {

struct Mesh {
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
  std::size_t vertex_count() const { return vertices.size() / 3; }
};

// Unit-radius icosphere subdivided `levels` times (20 * 4^levels faces).
Mesh icosphere(int levels, float radius = 1.0f);
// A closed box with a handle-like second box: concave silhouettes, long thin faces.
Mesh two_boxes();
// `count` overlapping wedge triangles in the z = 0 plane, all sharing the centre vertex 0, with
// outer vertices at random angles and radii up to `radius`.
Mesh wedge_pile(int count, float radius, std::uint32_t seed);
// Random triangles in [-1, 1]^3, some nearly degenerate.
Mesh triangle_soup(int count, std::uint32_t seed);

// A view looking at the origin from `distance` metres with a random rotation.
View random_view(std::mt19937& rng, float distance, float focal, int width, int height);

reference::Scene reference_scene(const Mesh& mesh, const View& view, int width, int height,
                                 double sigma = 1.64);

// Labels (0 bg, 1 object, 2 ignored) from a reference silhouette of a perturbed pose, with an
// ignored band, so losses and gradients are non-trivial.
std::vector<std::uint8_t> labels_from(const std::vector<double>& silhouette, int width, int height,
                                      std::mt19937& rng);

}  // namespace copvk::test
