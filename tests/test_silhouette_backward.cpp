#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <utility>

#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;

namespace {

// Largest element error relative to the largest reference element.
double relative_error(const float* gpu, const std::vector<double>& ref) {
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    worst = std::max(worst, std::abs(double(gpu[i]) - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return scale > 0 ? worst / scale : worst;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// How many elements differ in any bit (the sizes must match).
std::size_t differing(const std::vector<float>& a, const std::vector<float>& b) {
  REQUIRE(a.size() == b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return n;
}

struct Case {
  test::Mesh mesh;
  int width, height;
  float focal;
};

}  // namespace

TEST_CASE("mask-loss gradients match the reference", "[backward]") {
  const Case cases[] = {{test::icosphere(2), 40, 36, 38.0f},
                        {test::two_boxes(), 37, 41, 40.0f},
                        {test::triangle_soup(50, 9), 40, 40, 36.0f}};
  std::uint32_t seed = 10;
  // Long list passes take the fused forward+backward pass; 4-entry passes the separate ones.
  for (const Case& c : cases) {
    for (auto [kind, pass_length] :
         {std::pair{MaskLossKind::Normalized, 16384u},
          std::pair{MaskLossKind::SumOfSquares, 16384u}, std::pair{MaskLossKind::Normalized, 4u}}) {
      RenderSettings s;
      s.width = c.width;
      s.height = c.height;
      s.max_list_pass = pass_length;
      SilhouetteRenderer renderer(test::context(), c.mesh.vertices, c.mesh.faces, s);
      std::mt19937 rng(seed++);
      std::vector<View> views;
      std::vector<std::uint8_t> labels;
      std::vector<reference::Scene> scenes;
      for (int b = 0; b < 3; ++b) {
        View v = test::random_view(rng, 3.0f, c.focal, c.width, c.height);
        views.push_back(v);
        scenes.push_back(test::reference_scene(c.mesh, v, c.width, c.height));
        auto target = reference::silhouette(test::reference_scene(
            c.mesh, test::random_view(rng, 3.0f, c.focal, c.width, c.height), c.width, c.height));
        // Mix the object's own silhouette with a shifted one so the loss is neither 0 nor clamped.
        auto own = reference::silhouette(scenes.back()).silhouette;
        for (std::size_t i = 0; i < own.size(); ++i)
          own[i] = std::max(own[i], target.silhouette[i]);
        auto l = test::labels_from(own, c.width, c.height, rng);
        labels.insert(labels.end(), l.begin(), l.end());
      }
      auto gpu = renderer.mask_loss(views, labels, kind, true);
      for (int b = 0; b < 3; ++b) {
        std::vector<std::uint8_t> lb(labels.begin() + std::size_t(b) * c.width * c.height,
                                     labels.begin() + std::size_t(b + 1) * c.width * c.height);
        auto ref = reference::mask_loss(scenes[b], lb, kind);
        INFO("view " << b << " loss " << ref.loss << " kind " << int(kind) << " pass length "
                     << pass_length);
        REQUIRE(ref.loss > 0);
        REQUIRE(max_abs(ref.grad_camera) > 0);
        CHECK(std::abs(gpu.loss[b] - ref.loss) <= 1e-4 * std::max(1.0, std::abs(ref.loss)));
        double worst = 0;  // the silhouettes kept by the loss call are the forward's
        for (std::size_t i = 0; i < ref.silhouette.size(); ++i)
          worst = std::max(
              worst, std::abs(gpu.silhouettes[b * ref.silhouette.size() + i] - ref.silhouette[i]));
        CHECK(worst <= 1e-4);
        CHECK(relative_error(gpu.grad_vertices.data() + std::size_t(b) * c.mesh.vertex_count() * 3,
                             ref.grad_camera) <= 1e-3);
      }
    }
  }
}

TEST_CASE("targets prepared once serve every call and every chunk", "[backward]") {
  test::Mesh mesh = test::icosphere(2);
  RenderSettings s;
  s.width = 24;
  s.height = 20;
  s.max_chunk_images = 2;  // 5 images in 3 submissions: each takes its slice of the targets
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  std::mt19937 rng(21);
  std::vector<std::uint8_t> labels;
  for (int b = 0; b < 5; ++b) {
    auto target = reference::silhouette(test::reference_scene(
        mesh, test::random_view(rng, 3.0f, 24.0f, s.width, s.height), s.width, s.height));
    auto l = test::labels_from(target.silhouette, s.width, s.height, rng);
    labels.insert(labels.end(), l.begin(), l.end());
  }
  const MaskTargets targets = renderer.prepare_targets(labels);
  REQUIRE(targets.images() == 5);
  for (int step = 0; step < 2; ++step) {
    std::vector<View> views;
    for (int b = 0; b < 5; ++b) views.push_back(test::random_view(rng, 3.0f, 24.0f, 24, 20));
    auto gpu = renderer.mask_loss(views, targets, MaskLossKind::SumOfSquares);
    for (int b = 0; b < 5; ++b) {
      std::vector<std::uint8_t> lb(labels.begin() + b * 480, labels.begin() + (b + 1) * 480);
      auto ref = reference::mask_loss(test::reference_scene(mesh, views[b], 24, 20), lb,
                                      MaskLossKind::SumOfSquares);
      INFO("step " << step << " view " << b);
      REQUIRE(ref.loss > 0);
      CHECK(std::abs(gpu.loss[b] - ref.loss) <= 1e-4 * std::max(1.0, ref.loss));
      CHECK(relative_error(gpu.grad_vertices.data() + std::size_t(b) * mesh.vertex_count() * 3,
                           ref.grad_camera) <= 1e-3);
    }
  }
}

TEST_CASE("a clamped mask loss has zero gradient", "[backward]") {
  test::Mesh mesh = test::icosphere(1);
  RenderSettings s;
  s.width = 32;
  s.height = 32;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  std::mt19937 rng(5);
  std::vector<View> views = {test::random_view(rng, 3.0f, 30.0f, 32, 32)};
  std::vector<std::uint8_t> labels(32 * 32, 0);
  labels[0] = 1;  // one object pixel: the normalised loss is far above 100
  auto out = renderer.mask_loss(views, labels, MaskLossKind::Normalized);
  CHECK(out.loss[0] == Approx(100.0f));
  for (float g : out.grad_vertices) REQUIRE(g == 0.0f);
  s.max_list_pass = 2;  // the separate forward and backward passes clamp too
  SilhouetteRenderer multipass(test::context(), mesh.vertices, mesh.faces, s);
  out = multipass.mask_loss(views, labels, MaskLossKind::Normalized);
  CHECK(out.loss[0] == Approx(100.0f));
  for (float g : out.grad_vertices) REQUIRE(g == 0.0f);
}

TEST_CASE("the plain dL/dS backward matches the reference", "[backward]") {
  test::Mesh mesh = test::icosphere(2);
  const int W = 40, H = 34;
  RenderSettings s;
  s.width = W;
  s.height = H;
  s.max_list_pass = 5;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<View> views;
  std::vector<float> grad_image;
  for (int b = 0; b < 3; ++b) {
    views.push_back(test::random_view(rng, 3.0f, 34.0f, W, H));
    for (int i = 0; i < W * H; ++i) grad_image.push_back(u(rng));
  }
  auto gpu = renderer.backward(views, grad_image);
  for (int b = 0; b < 3; ++b) {
    std::vector<double> g(grad_image.begin() + b * W * H, grad_image.begin() + (b + 1) * W * H);
    auto ref = reference::backward(test::reference_scene(mesh, views[b], W, H), g);
    REQUIRE(max_abs(ref.grad_camera) > 0);
    CHECK(relative_error(gpu.data() + std::size_t(b) * mesh.vertex_count() * 3, ref.grad_camera) <=
          1e-3);
  }
}

TEST_CASE("reference and GPU gradients agree with central finite differences", "[backward]") {
  test::Mesh mesh = test::two_boxes();
  const int W = 36, H = 32;
  std::mt19937 rng(77);
  View view = test::random_view(rng, 3.0f, 36.0f, W, H);
  reference::Scene scene = test::reference_scene(mesh, view, W, H);
  auto target = reference::silhouette(
      test::reference_scene(mesh, test::random_view(rng, 3.0f, 36.0f, W, H), W, H));
  auto labels = test::labels_from(target.silhouette, W, H, rng);
  auto analytic = reference::mask_loss(scene, labels, MaskLossKind::Normalized);

  RenderSettings s;
  s.width = W;
  s.height = H;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  auto gpu = renderer.mask_loss(std::vector<View>{view}, labels, MaskLossKind::Normalized);
  // GPU vertex gradients are camera-frame, like the reference's.
  const double h = 1e-6;
  int compared = 0, at_kinks = 0;
  for (std::size_t i = 0; i < scene.vertices_camera.size(); ++i) {
    reference::Scene plus = scene, minus = scene;
    plus.vertices_camera[i] += h;
    minus.vertices_camera[i] -= h;
    auto ep = reference::mask_loss(plus, labels, MaskLossKind::Normalized);
    auto em = reference::mask_loss(minus, labels, MaskLossKind::Normalized);
    if (ep.pattern != analytic.pattern || em.pattern != analytic.pattern) {
      ++at_kinks;  // an edge switch or the cut-off lies within h: the derivative is not defined
      continue;
    }
    const double fd = (ep.loss - em.loss) / (2 * h);
    const double scale = std::max(1e-3 * max_abs(analytic.grad_camera), std::abs(fd));
    INFO("coordinate " << i << " fd " << fd << " analytic " << analytic.grad_camera[i] << " gpu "
                       << gpu.grad_vertices[i]);
    CHECK(std::abs(analytic.grad_camera[i] - fd) <= 1e-3 * scale);
    CHECK(std::abs(gpu.grad_vertices[i] - fd) <=
          2e-3 * std::max(scale, 1e-2 * max_abs(analytic.grad_camera)));
    ++compared;
  }
  INFO(compared << " coordinates compared, " << at_kinks << " at kinks");
  CHECK(compared >= int(scene.vertices_camera.size()) * 3 / 4);
}

TEST_CASE("object-frame gradients match finite differences of the object vertices", "[backward]") {
  test::Mesh mesh = test::two_boxes();
  const int W = 34, H = 30;
  std::mt19937 rng(31);
  View view = test::random_view(rng, 3.0f, 34.0f, W, H);
  auto target = reference::silhouette(
      test::reference_scene(mesh, test::random_view(rng, 3.0f, 34.0f, W, H), W, H));
  auto labels = test::labels_from(target.silhouette, W, H, rng);
  RenderSettings s;
  s.width = W;
  s.height = H;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  auto gpu = renderer.mask_loss(std::vector<View>{view}, labels, MaskLossKind::SumOfSquares);
  const auto object = object_frame_gradients(view, gpu.grad_vertices);
  auto base = reference::mask_loss(test::reference_scene(mesh, view, W, H), labels,
                                   MaskLossKind::SumOfSquares);
  const double scale = max_abs(base.grad_camera) * view.scale;  // object gradients' magnitude
  const float h = 1e-4f;
  int compared = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    test::Mesh plus = mesh, minus = mesh;
    plus.vertices[i] += h;
    minus.vertices[i] -= h;
    auto ep = reference::mask_loss(test::reference_scene(plus, view, W, H), labels,
                                   MaskLossKind::SumOfSquares);
    auto em = reference::mask_loss(test::reference_scene(minus, view, W, H), labels,
                                   MaskLossKind::SumOfSquares);
    if (ep.pattern != base.pattern || em.pattern != base.pattern) continue;  // a kink in reach
    const double fd = (ep.loss - em.loss) / (double(plus.vertices[i]) - double(minus.vertices[i]));
    INFO("coordinate " << i << " fd " << fd << " gpu " << object[i]);
    CHECK(std::abs(object[i] - fd) <= 2e-3 * std::max(std::abs(fd), 0.05 * scale));
    ++compared;
  }
  CHECK(compared >= int(mesh.vertices.size()) * 3 / 4);
}

// Binning workgroups run in any order on lavapipe's threads as on a GPU's cores. In a triangle
// soup a tile's faces come from many workgroups: the tile lists, and so the products and sums
// over them, must still come out the same every time.
TEST_CASE("silhouettes and mask-loss gradients repeat bit for bit across calls", "[backward]") {
  test::Mesh mesh = test::triangle_soup(1200, 5);
  std::mt19937 rng(31);
  RenderSettings s;
  s.width = 128;
  s.height = 128;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, s);
  std::vector<View> views, targets_from;
  for (int b = 0; b < 4; ++b) {
    views.push_back(test::random_view(rng, 3.0f, 80.0f, s.width, s.height));
    targets_from.push_back(test::random_view(rng, 3.0f, 80.0f, s.width, s.height));
  }
  const std::vector<float> target = renderer.render(targets_from);
  std::vector<std::uint8_t> labels(target.size());
  for (std::size_t i = 0; i < target.size(); ++i)
    labels[i] = i % 7 == 0 ? 2 : target[i] > 0.5f ? 1 : 0;
  const MaskTargets prepared = renderer.prepare_targets(labels);
  const auto first = renderer.mask_loss(views, prepared, MaskLossKind::Normalized, true);
  REQUIRE(max_abs(std::vector<double>(first.grad_vertices.begin(), first.grad_vertices.end())) > 0);
  for (int repeat = 0; repeat < 4; ++repeat) {
    const auto again = renderer.mask_loss(views, prepared, MaskLossKind::Normalized, true);
    INFO("repeat " << repeat);
    CHECK(differing(again.loss, first.loss) == 0);
    CHECK(differing(again.silhouettes, first.silhouettes) == 0);
    CHECK(differing(again.grad_vertices, first.grad_vertices) == 0);
  }
}
