#pragma once
// Plain double-precision, brute-force soft silhouette (every pixel against every face, no
// binning): the test oracle for the GPU renderer and nothing else.
#include <cstdint>
#include <vector>

#include "copvk/engine/silhouette_renderer.h"

namespace copvk::reference {

struct Scene {
  std::vector<double> vertices_camera;  // xyz per vertex, camera frame
  std::vector<std::uint32_t> faces;
  Intrinsics K;
  int width = 0, height = 0;
  double sigma = 1.64;
  double near_z = 0.01;
};

// Camera-frame vertices of `vertices_object` under a view (in double).
std::vector<double> pose_vertices(const std::vector<float>& vertices_object, const View& view);

struct Evaluation {
  std::vector<double> silhouette;   // H x W
  double loss = 0;                  // when asked for
  std::vector<double> grad_camera;  // dLoss / dV_camera, 3 per vertex, when asked for
  // 1 for vertices of edges that tie for nearest (within 1e-6 px^2, nearest points over 1e-3 px
  // apart) at some pixel with a gradient: there the derivative jumps.
  std::vector<std::uint8_t> kink_vertices;
  std::uint64_t pattern = 0;  // hash of which (pixel, face) pairs count and their nearest
                              // edges: equal patterns mean no kink lies between two inputs
};

Evaluation silhouette(const Scene& scene);
// Loss and gradient for a mask loss kind and per-pixel labels (0 bg, 1 object, 2 ignored).
Evaluation mask_loss(const Scene& scene, const std::vector<std::uint8_t>& labels,
                     MaskLossKind kind);
// Gradient for an arbitrary dL/dS image.
Evaluation backward(const Scene& scene, const std::vector<double>& grad_silhouette);

}  // namespace copvk::reference
