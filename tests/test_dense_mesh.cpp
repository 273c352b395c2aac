#include <catch2/catch.hpp>

#include <cmath>

#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;

namespace {

constexpr int kWidth = 20, kHeight = 18;

SilhouetteRenderer pile_renderer(const test::Mesh& mesh) {
  RenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  return SilhouetteRenderer(test::context(), mesh.vertices, mesh.faces, s);
}

// The pile seen tilted by 40 degrees about x, so the disc is an ellipse.
View pile_view() {
  View view;
  view.T_camera_from_object = {1, 0,      0,      0.01f, 0, 0.766f, -0.643f, -0.01f,
                               0, 0.643f, 0.766f, 1.0f,  0, 0,      0,       1};
  view.K = {40, 40, 10, 9};
  return view;
}

double worst_difference(const std::vector<float>& gpu, const std::vector<double>& ref) {
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    worst = std::max(worst, std::abs(double(gpu[i]) - ref[i]));
  return worst;
}

}  // namespace

// lavapipe silently stops any shader loop after 65,535 iterations. A pile of 70,000 wedges
// around one shared vertex puts all of them into the list of the tile at the centre, and the
// centre vertex has 70,000 incident faces: a renderer that walked a whole list or a whole vertex
// star in one invocation would drop faces and disagree with the reference.
TEST_CASE("a dense mesh with more than 65,535 faces over one tile renders exactly",
          "[forward][dense][not-sanitized]") {
  test::Mesh mesh = test::wedge_pile(70000, 0.2f, 5);
  REQUIRE(mesh.faces.size() / 3 > 65535);
  const int W = kWidth, H = kHeight;
  SilhouetteRenderer renderer = pile_renderer(mesh);
  const View view = pile_view();
  std::vector<View> views = {view};
  auto gpu = renderer.render(views);
  INFO("longest tile list: " << renderer.stats().max_tile_list);
  REQUIRE(renderer.stats().max_tile_list > 65535);
  // Binning fills the lists in scheduling order; the long one is sorted by face before drawing.
  CHECK(renderer.render(views) == gpu);
  auto ref = reference::silhouette(test::reference_scene(mesh, view, W, H));
  CHECK(worst_difference(gpu, ref.silhouette) <= 1e-4);

  // The backward pass walks the same lists: its gradient must match too.
  std::vector<float> grad_image(W * H);
  for (int i = 0; i < W * H; ++i) grad_image[i] = float((i * 7919) % 13) / 13.0f - 0.5f;
  auto grad = renderer.backward(views, grad_image);
  CHECK(renderer.backward(views, grad_image) == grad);
  std::vector<double> g(grad_image.begin(), grad_image.end());
  auto ref_grad = reference::backward(test::reference_scene(mesh, view, W, H), g);
  double err = 0, scale = 0;
  std::size_t at_kinks = 0;
  for (std::size_t i = 0; i < ref_grad.grad_camera.size(); ++i) {
    scale = std::max(scale, std::abs(ref_grad.grad_camera[i]));
    // Pixels on a face's medial axis (two edges equally near) are kinks: float and double may
    // pick different edges there, and both one-sided derivatives are right.
    if (ref_grad.kink_vertices[i / 3]) {
      ++at_kinks;
      continue;
    }
    err = std::max(err, std::abs(double(grad[i]) - ref_grad.grad_camera[i]));
  }
  REQUIRE(scale > 0);
  INFO(at_kinks / 3 << " vertices at kinks");
  CHECK(at_kinks < ref_grad.grad_camera.size() / 100);
  CHECK(err / scale <= 1e-3);
}

// Lists up to 1,024 entries are put in face order by ranking, longer ones by a sort first: both
// sides of that length, and a length that is not a power of two, render as the reference does.
TEST_CASE("tile lists either side of the ranked length render exactly", "[forward][dense]") {
  for (int count : {1024, 1025, 3000}) {
    test::Mesh mesh = test::wedge_pile(count, 0.2f, 5);
    SilhouetteRenderer renderer = pile_renderer(mesh);
    std::vector<View> views = {pile_view()};
    auto gpu = renderer.render(views);
    INFO(count << " faces, longest tile list " << renderer.stats().max_tile_list);
    CHECK(renderer.stats().max_tile_list == std::size_t(count));
    CHECK(renderer.render(views) == gpu);
    auto ref = reference::silhouette(test::reference_scene(mesh, views[0], kWidth, kHeight));
    CHECK(worst_difference(gpu, ref.silhouette) <= 1e-4);
  }
}
