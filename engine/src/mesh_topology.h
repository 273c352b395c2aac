#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

// Each vertex's (face, corner) incidences, cut into pieces of at most `max_piece` so the GPU
// gather that sums face-corner gradients into vertices never runs a long loop.
struct VertexIncidence {
  std::vector<std::uint32_t> incidence;              // face * 4 + corner, grouped by vertex
  std::vector<std::array<std::uint32_t, 4>> pieces;  // (begin, end, 0, 0) into incidence
  std::vector<std::uint32_t> vertex_pieces;          // vertex v owns pieces [vp[v], vp[v+1])
};

VertexIncidence build_vertex_incidence(std::span<const std::uint32_t> faces,
                                       std::uint32_t vertex_count, std::uint32_t max_piece);

}  // namespace copvk
