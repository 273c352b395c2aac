#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "copvk/engine/error.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {
RenderSettings small() {
  RenderSettings s;
  s.width = 16;
  s.height = 16;
  return s;
}
}  // namespace

TEST_CASE("bad meshes are rejected with clear errors", "[errors]") {
  Context& ctx = test::context();
  test::Mesh good = test::icosphere(0);
  std::vector<float> no_vertices;
  std::vector<std::uint32_t> no_faces;
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, no_vertices, good.faces, small()),
                    Contains("no vertices"));
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, good.vertices, no_faces, small()),
                    Contains("no faces"));
  test::Mesh nan = good;
  nan.vertices[7] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, nan.vertices, nan.faces, small()),
                    Contains("vertex 2") && Contains("non-finite"));
  test::Mesh out_of_range = good;
  out_of_range.faces[4] = 999;
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, out_of_range.vertices, out_of_range.faces, small()),
                    Contains("face 1") && Contains("vertex 999") && Contains("12 vertices"));
  try {
    SilhouetteRenderer(ctx, nan.vertices, nan.faces, small());
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::InvalidInput);
  }
}

TEST_CASE("bad batches and sizes are rejected with clear errors", "[errors]") {
  Context& ctx = test::context();
  test::Mesh mesh = test::icosphere(0);
  SilhouetteRenderer renderer(ctx, mesh.vertices, mesh.faces, small());
  std::vector<View> none;
  CHECK_THROWS_WITH(renderer.render(none), Contains("B = 0"));
  std::mt19937 rng(1);
  std::vector<View> one = {test::random_view(rng, 3, 10, 16, 16)};
  std::vector<std::uint8_t> short_labels(10, 0);
  CHECK_THROWS_WITH(renderer.mask_loss(one, short_labels, MaskLossKind::Normalized),
                    Contains("labels hold 10 values"));
  std::vector<std::uint8_t> bad_labels(256, 7);
  CHECK_THROWS_WITH(renderer.mask_loss(one, bad_labels, MaskLossKind::Normalized),
                    Contains("label 7"));
  CHECK_THROWS_WITH(renderer.prepare_targets(short_labels), Contains("multiple of H x W = 256"));
  std::vector<std::uint8_t> two_images(512, 0);
  MaskTargets two = renderer.prepare_targets(two_images);
  CHECK(two.images() == 2);
  CHECK_THROWS_WITH(renderer.mask_loss(one, two, MaskLossKind::Normalized),
                    Contains("hold 2 images") && Contains("one per view, 1"));
  RenderSettings wider = small();
  wider.width = 32;
  SilhouetteRenderer other(ctx, mesh.vertices, mesh.faces, wider);
  std::vector<std::uint8_t> wide_labels(512, 0);
  CHECK_THROWS_WITH(
      renderer.mask_loss(one, other.prepare_targets(wide_labels), MaskLossKind::Normalized),
      Contains("prepared for 32x16") && Contains("draws 16x16"));
  one[0].T_camera_from_object[5] = std::numeric_limits<float>::infinity();
  CHECK_THROWS_WITH(renderer.render(one), Contains("view 0") && Contains("not finite"));

  RenderSettings huge;
  huge.width = 1u << 15;
  huge.height = 1u << 15;  // 4 GiB per silhouette
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, mesh.vertices, mesh.faces, huge),
                    Contains("render size 32768x32768") && Contains("storage buffer"));
  RenderSettings zero = small();
  zero.width = 0;
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, mesh.vertices, mesh.faces, zero),
                    Contains("render size"));
  RenderSettings bad_sigma = small();
  bad_sigma.sigma_px = -1;
  CHECK_THROWS_WITH(SilhouetteRenderer(ctx, mesh.vertices, mesh.faces, bad_sigma),
                    Contains("sigma"));
}

TEST_CASE("device requests that match nothing are errors naming the devices", "[errors]") {
  std::vector<DeviceInfo> devices(2);
  devices[0] = {0, "llvmpipe (LLVM 15)", "cpu", "Mesa", 0, 8, true, ""};
  devices[1] = {1, "NVIDIA H100", "discrete", "NVIDIA", 0, 32, true, ""};
  CHECK(choose_device(devices, "") == 1);
  CHECK(choose_device(devices, "0") == 0);
  CHECK(choose_device(devices, "llvm") == 0);
  CHECK(choose_device(devices, "h100") == 1);
  CHECK_THROWS_WITH(choose_device(devices, "7"), Contains("out of range") && Contains("llvmpipe"));
  CHECK_THROWS_WITH(choose_device(devices, "radeon"),
                    Contains("radeon") && Contains("NVIDIA H100"));
  devices[1].usable = false;
  devices[1].unusable_reason = "no compute queue";
  CHECK(choose_device(devices, "") == 0);
  CHECK_THROWS_WITH(choose_device(devices, "1"), Contains("no compute queue"));
}

TEST_CASE("the validation layer is on in tests and its messages are caught", "[errors]") {
  Context& ctx = test::context();
  ctx.clear_validation_messages();
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = 0;  // invalid on purpose: size must be greater than 0
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  ctx.vk().vkCreateBuffer(ctx.device(), &info, nullptr, &buffer);
  if (buffer) ctx.vk().vkDestroyBuffer(ctx.device(), buffer, nullptr);
  auto messages = ctx.validation_messages();
  ctx.clear_validation_messages();  // expected here; any other message fails its test case
  REQUIRE(messages.size() == 1);
  CHECK_THAT(messages[0], Contains("VUID-VkBufferCreateInfo-size-00912"));
}
