#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "copvk/engine/context.h"

namespace copvk {

// A point (X, Y, Z) of the camera frame (x right, y down, z forward) projects to
// (fx X/Z + cx, fy Y/Z + cy) in continuous pixel coordinates, where pixel (i, j) covers
// [i, i+1) x [j, j+1) and is sampled at its centre (i + 0.5, j + 0.5). An OpenCV camera matrix
// puts pixel centres at integers: its cx, cy are 0.5 smaller (optim/geometry/roi_crop.h converts).
struct Intrinsics {
  float fx = 0, fy = 0, cx = 0, cy = 0;
};

// One image of a batch: where the object is and how the camera sees it.
// V_camera = T_camera_from_object * (scale * V_object).
struct View {
  std::array<float, 16> T_camera_from_object{};  // row-major
  float scale = 1.0f;
  Intrinsics K;
};

// Chains camera-frame vertex gradients (3 per vertex) of one view to the object frame:
// dL/dv_object = scale * A^T dL/dv_camera, A the 3x3 block of T_camera_from_object.
std::vector<double> object_frame_gradients(const View& view, std::span<const float> grad_camera);

// Target label per pixel of the mask loss.
enum class Label : std::uint8_t { Background = 0, Object = 1, Ignored = 2 };

enum class MaskLossKind {
  Normalized,    // E_mask (docs/method.md) = min(100, sum (keep*S - ref)^2 / (sum ref + 1e-7))
  SumOfSquares,  // sum (keep*S - ref)^2
};

// Target labels packed once into the raster shaders' layout, for calls that reuse the same
// targets (an optimiser's steps). Made by SilhouetteRenderer::prepare_targets; usable with any
// renderer of the same image size on the same kind of device.
class MaskTargets {
 public:
  struct Packed;  // engine-internal
  explicit MaskTargets(std::unique_ptr<const Packed> packed);
  ~MaskTargets();
  MaskTargets(MaskTargets&&) noexcept;
  MaskTargets& operator=(MaskTargets&&) noexcept;

  std::size_t images() const;
  const Packed& packed() const { return *packed_; }

 private:
  std::unique_ptr<const Packed> packed_;
};

struct RenderSettings {
  std::uint32_t width = 256;
  std::uint32_t height = 256;
  float sigma_px = 1.64f;  // px^2, SoftRas/PyTorch3D blur
  float near_z = 0.01f;    // metres
  // Tile-list entries one raster pass walks; keeps every shader loop far below lavapipe's
  // 65,535-iteration cap.
  std::uint32_t max_list_pass = 16384;
  std::uint32_t max_chunk_images = 64;  // images per GPU submission (fewer when memory says so)
  bool timestamps = false;              // per-pass GPU times in stats()
};

struct RenderStats {
  std::size_t images = 0;
  std::size_t chunks = 0;
  std::size_t list_entries = 0;  // (face, tile) pairs binned, all images
  std::size_t max_tile_list = 0;
  std::uint32_t tile_pixels = 0;  // pixels per tile: list entries x tile_pixels = pairs visited
  std::vector<std::pair<std::string, double>> gpu_ms;  // per shader, summed over chunks
};

// Batched soft-silhouette renderer of one triangle mesh (docs/method.md, "Soft silhouette"):
// S(p) = 1 - prod_f (1 - sigmoid(-d_f(p) / sigma)), with its exact gradient, on the GPU.
class SilhouetteRenderer {
 public:
  // `vertices`: xyz per vertex in the object frame; `faces`: 3 indices per triangle.
  SilhouetteRenderer(const Context& context, std::span<const float> vertices,
                     std::span<const std::uint32_t> faces, const RenderSettings& settings = {});
  ~SilhouetteRenderer();
  SilhouetteRenderer(const SilhouetteRenderer&) = delete;
  SilhouetteRenderer& operator=(const SilhouetteRenderer&) = delete;

  std::uint32_t vertex_count() const;
  std::uint32_t face_count() const;
  const RenderSettings& settings() const;
  // The blur (px^2) of later calls, for an optimiser's coarse-to-fine schedule. Throws
  // copvk::Error unless positive and finite.
  void set_sigma(float sigma_px);

  // Silhouettes S, B x height x width, row-major.
  std::vector<float> render(std::span<const View> views);

  struct MaskLossResult {
    std::vector<float> loss;           // B
    std::vector<float> grad_vertices;  // B x V x 3: dLoss_b / dV_camera
    std::vector<float> silhouettes;    // B x H x W when asked for
  };
  // `labels`: B x height x width values of Label.
  MaskTargets prepare_targets(std::span<const std::uint8_t> labels) const;
  MaskLossResult mask_loss(std::span<const View> views, const MaskTargets& targets,
                           MaskLossKind kind, bool keep_silhouettes = false);
  MaskLossResult mask_loss(std::span<const View> views, std::span<const std::uint8_t> labels,
                           MaskLossKind kind, bool keep_silhouettes = false);

  // Vertex gradients (B x V x 3, camera frame) for a given dL/dS image per view.
  std::vector<float> backward(std::span<const View> views, std::span<const float> grad_silhouettes);

  const RenderStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copvk
