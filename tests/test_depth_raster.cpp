// The GPU depth rasterizer against the double-precision reference of the same rules.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "copvk/engine/depth_rasterizer.h"
#include "copvk/engine/error.h"
#include "reference/depth_raster_reference.h"
#include "support/scenes.h"
#include "support/test_context.h"

namespace {

using copvk::DepthImage;
using copvk::Intrinsics;
using copvk::reference::DepthCamera;

// Two meshes in one soup, posed into the camera frame by `views`.
struct Soup {
  std::vector<float> vertices;
  std::vector<std::uint32_t> faces;
  void add(const copvk::test::Mesh& mesh, const copvk::View& view) {
    const auto base = static_cast<std::uint32_t>(vertices.size() / 3);
    const auto& T = view.T_camera_from_object;
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
      const float* p = &mesh.vertices[3 * i];
      for (int r = 0; r < 3; ++r)
        vertices.push_back(view.scale *
                               (T[4 * r] * p[0] + T[4 * r + 1] * p[1] + T[4 * r + 2] * p[2]) +
                           T[4 * r + 3]);
    }
    for (std::uint32_t f : mesh.faces) faces.push_back(base + f);
  }
};

DepthCamera camera_of(const Intrinsics& K, int w, int h) { return {K.fx, K.fy, K.cx, K.cy, w, h}; }

}  // namespace

TEST_CASE("depth raster: nearest triangles agree with the reference", "[raster]") {
  constexpr int W = 96, H = 72;
  std::mt19937 rng(7);
  Soup soup;
  copvk::View a = copvk::test::random_view(rng, 1.0f, 80.0f, W, H);
  copvk::View b = copvk::test::random_view(rng, 0.9f, 80.0f, W, H);
  soup.add(copvk::test::icosphere(2, 0.3f), a);
  soup.add(copvk::test::two_boxes(), b);
  const Intrinsics K = a.K;

  copvk::DepthRasterizer raster(copvk::test::context(), W, H);
  const DepthImage gpu = raster.render(soup.vertices, soup.faces, K);
  const auto ref = copvk::reference::depth_raster(soup.vertices, soup.faces, camera_of(K, W, H));

  std::size_t covered = 0, same = 0;
  for (std::size_t i = 0; i < gpu.face.size(); ++i) {
    const bool gpu_empty = gpu.face[i] == DepthImage::kNoFace;
    const bool ref_empty = ref.face[i] == UINT32_MAX;
    if (!ref_empty) ++covered;
    if (gpu.face[i] == ref.face[i]) {
      ++same;
      if (!gpu_empty) REQUIRE(gpu.depth[i] == Approx(ref.depth[i]).epsilon(1e-5));
      continue;
    }
    // A different answer is only allowed where float rounding decides: on an edge (the reference
    // says the GPU's face misses the pixel by a hair) or between faces at equal depth.
    INFO("pixel " << i);
    REQUIRE(!gpu_empty);
    REQUIRE(!ref_empty);
    const double d_gpu = copvk::reference::triangle_depth_at(
        soup.vertices, soup.faces, gpu.face[i], int(i % W), int(i / W), camera_of(K, W, H));
    if (std::isfinite(d_gpu)) REQUIRE(d_gpu == Approx(ref.depth[i]).epsilon(1e-5));
    REQUIRE(gpu.depth[i] == Approx(ref.depth[i]).epsilon(1e-4));
  }
  INFO("covered " << covered << ", same " << same);
  REQUIRE(covered > std::size_t(W * H / 10));
  REQUIRE(double(same) / double(gpu.face.size()) > 0.999);
}

TEST_CASE("depth raster: the nearer of two overlapping squares wins, exactly on its pixels",
          "[raster]") {
  constexpr int W = 32, H = 24;
  // Camera-frame squares: far one covering x, y in [-1, 1] at z = 4, near one [0, 1]^2 at z = 2.
  // With f = 8, c = (16, 12): the far square spans pixels 14..17 x 10..13 (centres inside
  // [14, 18) x [10, 14)), the near one pixels 16..19 x 12..15.
  std::vector<float> v = {-1, -1, 4, 1, -1, 4, 1, 1, 4, -1, 1, 4,
                          0,  0,  2, 1, 0,  2, 1, 1, 2, 0,  1, 2};
  std::vector<std::uint32_t> f = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  copvk::DepthRasterizer raster(copvk::test::context(), W, H);
  const DepthImage img = raster.render(v, f, {8, 8, 16, 12});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::uint32_t face = img.face[y * W + x];
      const bool near = x >= 16 && x <= 19 && y >= 12 && y <= 15;
      const bool far = x >= 14 && x <= 17 && y >= 10 && y <= 13;
      INFO(x << "," << y);
      if (near) {
        REQUIRE((face == 2 || face == 3));
        REQUIRE(img.depth[y * W + x] == 2.0f);
      } else if (far) {
        REQUIRE((face == 0 || face == 1));
        REQUIRE(img.depth[y * W + x] == Approx(4.0f));
      } else {
        REQUIRE(face == DepthImage::kNoFace);
        REQUIRE(std::isinf(img.depth[y * W + x]));
      }
    }
}

TEST_CASE("depth raster: triangles behind the near plane are skipped, bad input is refused",
          "[raster]") {
  copvk::DepthRasterizer raster(copvk::test::context(), 16, 16, 0.05f);
  std::vector<float> v = {-1, -1, 0.04f, 1, -1, 1, 0, 1, 1};
  std::vector<std::uint32_t> f = {0, 1, 2};
  const DepthImage img = raster.render(v, f, {8, 8, 8, 8});
  for (std::uint32_t face : img.face) REQUIRE(face == DepthImage::kNoFace);
  std::vector<std::uint32_t> bad = {0, 1, 3};
  REQUIRE_THROWS_AS(raster.render(v, bad, {8, 8, 8, 8}), copvk::Error);
  v[0] = NAN;
  REQUIRE_THROWS_AS(raster.render(v, f, {8, 8, 8, 8}), copvk::Error);
}

TEST_CASE("depth raster: the same input gives the same image", "[raster]") {
  constexpr int W = 64, H = 48;
  std::mt19937 rng(3);
  Soup soup;
  copvk::View a = copvk::test::random_view(rng, 1.0f, 60.0f, W, H);
  soup.add(copvk::test::triangle_soup(300, 5), a);
  copvk::DepthRasterizer raster(copvk::test::context(), W, H);
  const DepthImage first = raster.render(soup.vertices, soup.faces, a.K);
  const DepthImage second = raster.render(soup.vertices, soup.faces, a.K);
  REQUIRE(first.face == second.face);
  REQUIRE(first.depth == second.depth);
}
