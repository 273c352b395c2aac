// Pipelines are laid out from their shaders' SPIR-V: the interface read from it, and the checks
// that stop the C++ side from drifting from the GLSL.
#include <catch2/catch.hpp>

#include "compute_pipeline.h"
#include "copvk/engine/error.h"
#include "shader_interface.h"
#include "shader_registry.h"
#include "support/test_context.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

constexpr VkFormat kF4 = VK_FORMAT_R32G32B32A32_SFLOAT, kU1 = VK_FORMAT_R32_UINT;

}  // namespace

TEST_CASE("The interface of every embedded shader reads from its SPIR-V", "[engine]") {
  const std::vector<std::string> names = shaders::names();
  REQUIRE(names.size() >= 27);  // 22 shaders and five sorting-network sizes
  for (const std::string& name : names) {
    INFO(name);
    const ShaderInterface s = shader_interface(shaders::spirv(name));
    CHECK_FALSE(s.bindings.empty());
    CHECK(s.push_constant_bytes > 0);
    CHECK(s.push_constant_bytes % 4 == 0);
  }
}

TEST_CASE("A shader's interface: bindings, texel types, push constants, constants", "[engine]") {
  // shaders/depth_raster.comp: four std430 buffers, nine 4-byte push constants.
  const ShaderInterface depth = shader_interface(shaders::spirv("depth_raster"));
  REQUIRE(depth.bindings.size() == 4);
  for (const ShaderBinding& b : depth.bindings) CHECK(b.kind == BindingKind::StorageBuffer);
  CHECK(depth.push_constant_bytes == 36);
  CHECK(depth.specialization_constants == 0);

  // shaders/push_energy.comp: float texel buffers at 0, 1 and 3, a std140 block at 2, storage
  // buffers at 4 and 5; its contact count is constant_id 0.
  const ShaderInterface push = shader_interface(shaders::spirv("push_energy"));
  REQUIRE(push.bindings.size() == 6);
  for (std::uint32_t b : {0u, 1u, 3u}) {
    CHECK(push.bindings[b].kind == BindingKind::UniformTexelBuffer);
    CHECK(push.bindings[b].texel == TexelType::Float);
  }
  CHECK(push.bindings[2].kind == BindingKind::UniformBuffer);
  CHECK(push.bindings[4].kind == BindingKind::StorageBuffer);
  CHECK(push.specialization_constants == 1);

  // shaders/raster_forward.comp: tile offsets read as uints, tiles as floats.
  const ShaderInterface raster = shader_interface(shaders::spirv("raster_forward"));
  CHECK(raster.bindings.at(0).texel == TexelType::Uint);
  CHECK(raster.bindings.at(1).texel == TexelType::Float);
  CHECK(raster.bindings.at(2).kind == BindingKind::StorageBuffer);
}

TEST_CASE("A pipeline refuses C++ declarations that disagree with its shader", "[engine]") {
  const Context& c = test::context();
  CHECK_NOTHROW(ComputePipeline(c, "depth_raster", 36));
  CHECK_THROWS_WITH(ComputePipeline(c, "depth_raster", 32),
                    Contains("declares 36 bytes of push constants; the C++ side passes 32"));
  CHECK_THROWS_WITH(ComputePipeline(c, "depth_raster", 36, {}, {{1, kU1}}),
                    Contains("binding 1 is not a texel buffer"));
  CHECK_THROWS_WITH(ComputePipeline(c, "push_energy", 0, {64}, {{0, kF4}, {1, kF4}}),
                    Contains("push constants"));
  const std::uint32_t bytes = shader_interface(shaders::spirv("push_energy")).push_constant_bytes;
  CHECK_THROWS_WITH(ComputePipeline(c, "push_energy", bytes, {64}, {{0, kF4}, {1, kF4}}),
                    Contains("binding 3 is a texel buffer; the C++ side gives it no format"));
  CHECK_THROWS_WITH(ComputePipeline(c, "push_energy", bytes, {64}, {{0, kF4}, {1, kU1}, {3, kF4}}),
                    Contains("binding 1 reads texels of another numeric type"));
  CHECK_THROWS_WITH(ComputePipeline(c, "push_energy", bytes, {}, {{0, kF4}, {1, kF4}, {3, kF4}}),
                    Contains("declares 1 specialization constants; the C++ side gives 0"));
  CHECK_NOTHROW(ComputePipeline(c, "push_energy", bytes, {64}, {{0, kF4}, {1, kF4}, {3, kF4}}));
}

TEST_CASE("The interface reader refuses modules it cannot read", "[engine]") {
  const auto words = shaders::spirv("depth_raster");
  std::vector<std::uint32_t> truncated(words.begin(), words.begin() + 5);  // the header
  truncated.push_back(0x00100000u | 71);  // an OpDecorate of 16 words, none of them there
  CHECK_THROWS_MATCHES(
      shader_interface(truncated), Error, Catch::Predicate<Error>([](const Error& e) {
        return e.kind() == ErrorKind::Device &&
               std::string(e.what()).find("SPIR-V module is truncated") != std::string::npos;
      }));
  CHECK_THROWS_WITH(shader_interface(std::vector<std::uint32_t>{1, 2, 3, 4, 5}),
                    Contains("no SPIR-V header"));
}
