#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

// Unit vertex normals (xyz per vertex) as docs/method.md ("Energies") defines them: the sum of
// the normals of the faces around each vertex, each weighted by the face's angle at that
// vertex. A vertex without non-degenerate faces gets (0, 0, 0).
std::vector<float> angle_weighted_normals(std::span<const float> vertices,
                                          std::span<const std::uint32_t> faces);

}  // namespace copvk
