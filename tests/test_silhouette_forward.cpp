#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "copvk/engine/error.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;

namespace {

double max_abs_difference(const std::vector<float>& gpu, const std::vector<double>& ref,
                          std::size_t offset) {
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    worst = std::max(worst, std::abs(double(gpu[offset + i]) - ref[i]));
  return worst;
}

void check_forward(const test::Mesh& mesh, int width, int height, float focal, int views,
                   std::uint32_t seed, RenderSettings settings = {}) {
  settings.width = width;
  settings.height = height;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, settings);
  std::mt19937 rng(seed);
  std::vector<View> batch;
  for (int i = 0; i < views; ++i)
    batch.push_back(test::random_view(rng, 3.0f, focal, width, height));
  const std::vector<float> gpu = renderer.render(batch);
  REQUIRE(gpu.size() == std::size_t(views) * width * height);
  for (int b = 0; b < views; ++b) {
    auto ref = reference::silhouette(
        test::reference_scene(mesh, batch[b], width, height, settings.sigma_px));
    double covered = 0;
    for (double s : ref.silhouette) covered += s;
    INFO("view " << b << " covers " << covered << " px");
    CHECK(covered > 10);  // the object is in view: the comparison means something
    CHECK(max_abs_difference(gpu, ref.silhouette, std::size_t(b) * width * height) <= 1e-4);
  }
}

}  // namespace

TEST_CASE("forward matches the brute-force reference on a sphere", "[forward]") {
  check_forward(test::icosphere(2), 48, 40, 40.0f, 5, 1);
}

TEST_CASE("forward matches the reference on concave boxes and a triangle soup", "[forward]") {
  check_forward(test::two_boxes(), 41, 37, 45.0f, 4, 2);
  check_forward(test::triangle_soup(60, 3), 40, 44, 40.0f, 4, 3);
}

TEST_CASE("forward matches the reference with another blur and split list passes", "[forward]") {
  RenderSettings s;
  s.sigma_px = 4.0f;
  s.max_list_pass = 3;     // many passes per tile: the pass boundaries must not change results
  s.max_chunk_images = 2;  // several submissions per batch
  check_forward(test::icosphere(1), 36, 36, 35.0f, 5, 4, s);
}

TEST_CASE("a renderer whose blur is changed renders as one made with that blur", "[forward]") {
  const test::Mesh mesh = test::two_boxes();
  std::mt19937 rng(9);
  std::vector<View> views;
  for (int i = 0; i < 3; ++i) views.push_back(test::random_view(rng, 3.0f, 40.0f, 40, 36));
  RenderSettings wide{40, 36}, sharp{40, 36};
  wide.sigma_px = 4.0f;
  sharp.sigma_px = 0.2f;
  SilhouetteRenderer changed(test::context(), mesh.vertices, mesh.faces, wide);
  const std::vector<float> before = changed.render(views);
  changed.set_sigma(0.2f);
  CHECK(changed.settings().sigma_px == 0.2f);
  SilhouetteRenderer made(test::context(), mesh.vertices, mesh.faces, sharp);
  const std::vector<float> after = changed.render(views), expected = made.render(views);
  CHECK(after == expected);
  CHECK(after != before);
  CHECK_THROWS_AS(changed.set_sigma(0.0f), Error);
}

TEST_CASE("faces behind the near plane are skipped and empty views are blank", "[forward]") {
  test::Mesh mesh = test::two_boxes();
  RenderSettings s;
  s.width = 32;
  s.height = 32;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  View behind;
  behind.T_camera_from_object = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -3, 0, 0, 0, 1};
  behind.K = {30, 30, 16, 16};
  View aside = behind;
  aside.T_camera_from_object[3] = 50;  // far to the side: nothing projects into the image
  aside.T_camera_from_object[11] = 3;
  std::vector<View> views = {behind, aside};
  auto sil = renderer.render(views);
  double total = 0;
  for (float v : sil) total += v;
  CHECK(total == 0.0);
}

TEST_CASE("a batch of 512 views splits into chunks and matches single-view renders", "[forward]") {
  test::Mesh mesh = test::icosphere(1);
  RenderSettings s;
  s.width = 24;
  s.height = 20;
  s.max_chunk_images = 100;  // 512 views in 6 submissions, the last one short
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  std::mt19937 rng(8);
  std::vector<View> views;
  for (int i = 0; i < 512; ++i) views.push_back(test::random_view(rng, 3.0f, 22.0f, 24, 20));
  auto batch = renderer.render(views);
  CHECK(renderer.stats().chunks == 6);
  REQUIRE(batch.size() == 512u * 24 * 20);
  for (int b : {0, 99, 100, 255, 511}) {
    auto single = renderer.render(std::vector<View>{views[b]});
    for (int i = 0; i < 24 * 20; ++i) REQUIRE(batch[std::size_t(b) * 24 * 20 + i] == single[i]);
  }
  auto ref = reference::silhouette(test::reference_scene(mesh, views[511], 24, 20));
  double worst = 0;
  for (int i = 0; i < 24 * 20; ++i)
    worst = std::max(worst, std::abs(double(batch[511u * 24 * 20 + i]) - ref.silhouette[i]));
  CHECK(worst <= 1e-4);
}

TEST_CASE("partly visible meshes, faces across the near plane and degenerate faces", "[forward]") {
  test::Mesh mesh = test::two_boxes();
  // Degenerate faces: a repeated vertex (a zero-length edge, zero area) and a collinear triple.
  mesh.faces.insert(mesh.faces.end(), {0, 0, 7, 1, 2, 1});
  const std::uint32_t n = static_cast<std::uint32_t>(mesh.vertex_count());
  mesh.vertices.insert(mesh.vertices.end(),
                       {-0.9f, 0.0f, 0.0f, -0.6f, 0.3f, 0.0f, -0.3f, 0.6f, 0.0f});
  mesh.faces.insert(mesh.faces.end(), {n, n + 1, n + 2});
  const int W = 40, H = 36;
  for (float sigma : {1.64f, 0.3f}) {
    RenderSettings s;
    s.width = W;
    s.height = H;
    s.sigma_px = sigma;
    SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
    View cut, edge;
    // The camera sits inside the boxes' depth range: faces with a vertex nearer than 0.01 m
    // are skipped, the rest still render.
    cut.T_camera_from_object = {1, 0, 0, 0.1f, 0, 1, 0, 0, 0, 0, 1, 0.3f, 0, 0, 0, 1};
    cut.K = {30, 30, 20, 18};
    // Object centred on the image's corner: three quarters of it fall outside.
    edge.T_camera_from_object = {0.8f, -0.6f, 0, 0, 0.6f, 0.8f, 0, 0, 0, 0, 1, 3.0f, 0, 0, 0, 1};
    edge.K = {40, 40, 0, 0};
    std::vector<View> views = {cut, edge};
    auto gpu = renderer.render(views);
    for (int b = 0; b < 2; ++b) {
      auto ref = reference::silhouette(test::reference_scene(mesh, views[b], W, H, sigma));
      double worst = 0, covered = 0;
      for (int i = 0; i < W * H; ++i) {
        worst = std::max(worst, std::abs(double(gpu[b * W * H + i]) - ref.silhouette[i]));
        covered += ref.silhouette[i];
      }
      INFO("view " << b << " sigma " << sigma);
      CHECK(covered > 20);
      CHECK(worst <= 1e-4);
    }
  }
}
