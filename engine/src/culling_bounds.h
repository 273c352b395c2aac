#pragma once
// Clusters of object vertices with bounding spheres, which let E_pull's nearest-vertex search
// skip whole clusters without changing which vertex it finds. Radii are rounded up so that
// float distances computed on the GPU never fall below the bound a sphere gives.
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

// Object vertices grouped into spatially compact clusters of at most `cluster_size`.
struct VertexClusters {
  std::vector<std::uint32_t> order;    // vertex indices, cluster by cluster, ascending within one
  std::vector<std::uint32_t> offsets;  // clusters + 1 offsets into `order`
  std::vector<float> spheres;          // x y z centre and radius per cluster, object frame
};
VertexClusters cluster_vertices(std::span<const float> vertices, std::uint32_t cluster_size);

}  // namespace copvk
