// The region of interest of docs/method.md ("Crops and masks"): the crop square, its
// intrinsics (checked by projecting points and by rendering), and the target labels.
#include <catch2/catch.hpp>

#include <random>

#include "copvk/optim/geometry/roi_crop.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;

namespace {

std::vector<std::uint8_t> box_mask(int width, int height, int x0, int x1, int y0, int y1) {
  std::vector<std::uint8_t> m(std::size_t(width) * height, 0);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m[std::size_t(y) * width + x] = 1;
  return m;
}

}  // namespace

TEST_CASE("ROI: the square is 1.8 times the box's longer side about its centre", "[optim]") {
  const auto mask = box_mask(64, 48, 10, 29, 5, 14);  // 20 x 10 pixels
  const auto crop = object_crop(mask, 64, 48);
  REQUIRE(crop);
  CHECK(crop->side == Approx(36.0));
  CHECK(crop->left == Approx(20.0 - 18.0));  // box [10, 30) centred on 20
  CHECK(crop->top == Approx(10.0 - 18.0));   // box [5, 15) centred on 10
  CHECK_FALSE(object_crop(std::vector<std::uint8_t>(64 * 48, 0), 64, 48));
  const auto one = object_crop(box_mask(64, 48, 7, 7, 3, 3), 64, 48);
  REQUIRE(one);
  CHECK(one->side == Approx(1.8));
  CHECK(one->left + one->side / 2 == Approx(7.5));
}

TEST_CASE("ROI: crop intrinsics project points where the crop samples them", "[optim]") {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.2, 0.2), depth(0.3, 1.0);
  const PinholeCamera camera{600, 610, 319.5, 239.5};  // OpenCV: pixel centres at integers
  const CropSquare crop{123.25, 57.5, 180.0};
  const int R = 256;
  const Intrinsics K = crop_intrinsics(camera, crop, R);
  for (int i = 0; i < 50; ++i) {
    const double X = u(rng), Y = u(rng), Z = depth(rng);
    // The point in the image, continuous coordinates: OpenCV's x plus 0.5.
    const double x = camera.fx * X / Z + camera.cx + 0.5, y = camera.fy * Y / Z + camera.cy + 0.5;
    // In the crop, by its intrinsics; mapped back through the crop square.
    const double cu = K.fx * X / Z + K.cx, cv = K.fy * Y / Z + K.cy;
    CHECK(crop.left + cu * crop.side / R == Approx(x).margin(1e-3));
    CHECK(crop.top + cv * crop.side / R == Approx(y).margin(1e-3));
    // The crop pixel holding the point samples an image pixel within half a crop pixel of it.
    const SourcePixel p = crop_source(crop, R, int(std::floor(cu)), int(std::floor(cv)));
    CHECK(std::abs(p.x + 0.5 - x) <= 0.5 + 0.5 * crop.side / R + 1e-9);
    CHECK(std::abs(p.y + 0.5 - y) <= 0.5 + 0.5 * crop.side / R + 1e-9);
  }
}

TEST_CASE("ROI: a crop rendered with its intrinsics matches the image rendered whole", "[optim]") {
  // A 36-pixel square at integer offsets: crop pixels are image pixels, one to one.
  const int W = 64, H = 48, R = 36;
  const auto crop = object_crop(box_mask(W, H, 10, 29, 5, 14), W, H);
  REQUIRE(crop);
  const test::Mesh ball = test::icosphere(2, 0.02f);
  const PinholeCamera camera{70, 70, 19.5, 9.5};
  View full{{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.3f, 0, 0, 0, 1},
            1.0f,
            {70, 70, float(camera.cx + 0.5), float(camera.cy + 0.5)}};
  View cropped = full;
  cropped.K = crop_intrinsics(camera, *crop, R);
  SilhouetteRenderer whole(test::context(), ball.vertices, ball.faces,
                           {std::uint32_t(W), std::uint32_t(H)});
  SilhouetteRenderer part(test::context(), ball.vertices, ball.faces,
                          {std::uint32_t(R), std::uint32_t(R)});
  const auto image = whole.render(std::span(&full, 1));
  const auto patch = part.render(std::span(&cropped, 1));
  double covered = 0;
  std::size_t compared = 0;
  for (int v = 0; v < R; ++v)
    for (int u = 0; u < R; ++u) {
      const SourcePixel p = crop_source(*crop, R, u, v);
      if (p.x < 0 || p.y < 0 || p.x >= W || p.y >= H) continue;  // off the image
      CHECK(patch[std::size_t(v) * R + u] ==
            Approx(image[std::size_t(p.y) * W + std::size_t(p.x)]).margin(1e-4));
      covered += patch[std::size_t(v) * R + u];
      ++compared;
    }
  CHECK(compared == std::size_t(R) * (R - 8));  // rows above the image (top = -8) are off it
  CHECK(covered > 50);                          // the ball is in the crop
}

TEST_CASE("ROI: labels: object wins, occluders and off-image pixels are ignored", "[optim]") {
  const int W = 8, H = 6;
  const auto object = box_mask(W, H, 2, 4, 2, 3);
  auto occluder = box_mask(W, H, 4, 7, 0, 5);
  const CropSquare crop{-2, 0, 12};  // 12 x 12 image pixels onto 12 x 12: one to one
  const auto labels = crop_labels(object, occluder, W, H, crop, 12);
  const auto at = [&](int u, int v) { return Label(labels[std::size_t(v) * 12 + u]); };
  CHECK(at(0, 0) == Label::Ignored);     // x = -2: off the image
  CHECK(at(2, 0) == Label::Background);  // x = 0, y = 0
  CHECK(at(4, 2) == Label::Object);      // x = 2, y = 2
  CHECK(at(6, 2) == Label::Object);      // x = 4: object and occluder, object wins
  CHECK(at(7, 2) == Label::Ignored);     // x = 5: occluder
  CHECK(at(3, 8) == Label::Ignored);     // y = 8: off the image
  const auto no_occluders = crop_labels(object, {}, W, H, crop, 12);
  CHECK(Label(no_occluders[2 * 12 + 7]) == Label::Background);
  // Down-sampling picks the pixel under each crop pixel's centre.
  const auto half = crop_labels(object, {}, W, H, CropSquare{0, 0, 8}, 4);
  CHECK(Label(half[1 * 4 + 1]) == Label::Object);      // centre (3, 3)
  CHECK(Label(half[0 * 4 + 0]) == Label::Background);  // centre (1, 1)
}
