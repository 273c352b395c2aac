#pragma once
// Double-precision brute-force reference of E_SG, E_push and E_pull (docs/method.md,
// "Energies"), straight from the definitions: E_SG over all T x T frame pairs, nearest
// neighbours by full sorts. The test oracle for the GPU, nothing else.
#include <cmath>
#include <cstdint>
#include <vector>

namespace copvk::reference {

struct GeometryScene {
  std::size_t inits = 0, frames = 0, vertices = 0;
  std::vector<double> posed;          // K x T x V x 3, hand frame
  std::vector<double> posed_normals;  // K x T x V x 3
  std::vector<double> contacts;       // T x C x 3
  std::vector<double> contact_normals;
  std::vector<std::uint32_t> region_offsets;
  std::uint32_t fingertip_regions = 5;
  std::vector<double> frame_weights;  // T
  double pull_reach = INFINITY;       // E_pull counts min(d, reach) per fingertip region
  std::size_t contact_count() const { return region_offsets.empty() ? 0 : region_offsets.back(); }
};

struct GeometryValue {
  std::vector<double> stable_grasp, push, pull;  // per init
  // K x T x V x 3 each: gradients with respect to the posed vertices (and, for E_pull, the posed
  // normals).
  std::vector<double> grad_stable_grasp, grad_push, grad_pull, grad_pull_normals;
};

GeometryValue geometry_energies(const GeometryScene& scene);

}  // namespace copvk::reference
