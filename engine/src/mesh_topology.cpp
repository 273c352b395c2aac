#include "mesh_topology.h"

namespace copvk {

VertexIncidence build_vertex_incidence(std::span<const std::uint32_t> faces,
                                       std::uint32_t vertex_count, std::uint32_t max_piece) {
  std::vector<std::uint32_t> start(vertex_count + 1, 0);
  for (std::uint32_t v : faces) ++start[v + 1];
  for (std::uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  VertexIncidence out;
  out.incidence.resize(faces.size());
  std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < faces.size(); ++i)
    out.incidence[cursor[faces[i]]++] = (i / 3) * 4 + (i % 3);
  out.vertex_pieces.reserve(vertex_count + 1);
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    out.vertex_pieces.push_back(static_cast<std::uint32_t>(out.pieces.size()));
    for (std::uint32_t b = start[v]; b < start[v + 1]; b += max_piece)
      out.pieces.push_back({b, std::min(b + max_piece, start[v + 1]), 0, 0});
  }
  out.vertex_pieces.push_back(static_cast<std::uint32_t>(out.pieces.size()));
  return out;
}

}  // namespace copvk
