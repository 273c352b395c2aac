#include "render_checks.h"

#include <cmath>

#include "copvk/engine/error.h"

namespace copvk {

std::string mib(std::uint64_t bytes) {
  return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB";
}

void check_mesh(const Context& c, std::span<const float> v, std::span<const std::uint32_t> f,
                const RenderSettings& s) {
  if (v.size() % 3 != 0) fail_input("mesh vertices must be xyz triples");
  if (f.size() % 3 != 0) fail_input("mesh faces must be index triples");
  if (v.empty()) fail_input("mesh has no vertices");
  if (f.empty()) fail_input("mesh has no faces");
  if (v.size() / 3 > (1u << 28) || f.size() / 3 > (1u << 28)) fail_input("mesh is too large");
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      fail_input("mesh vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
  const std::size_t nv = v.size() / 3;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] >= nv)
      fail_input("mesh face " + std::to_string(i / 3) + " uses vertex " + std::to_string(f[i]) +
                 " but the mesh has " + std::to_string(nv) + " vertices");
  if (s.width == 0 || s.height == 0) fail_input("render size must be at least 1x1");
  if (!(std::isfinite(s.sigma_px) && s.sigma_px > 0)) fail_input("sigma must be a positive number");
  if (!(std::isfinite(s.near_z) && s.near_z > 0)) fail_input("near_z must be a positive number");
  if (s.max_list_pass == 0 || s.max_list_pass > 32768)
    fail_input("max_list_pass must be between 1 and 32768");
  if (s.max_chunk_images == 0) fail_input("max_chunk_images must be at least 1");
  const std::uint64_t image_bytes = std::uint64_t(s.width) * s.height * 4;
  const std::uint64_t limit = c.limits().max_storage_buffer_range;
  if (image_bytes > limit || std::uint64_t(s.width) * s.height > (1u << 30))
    fail_input("render size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
               " needs " + mib(image_bytes) +
               " per image, more than this device's largest "
               "storage buffer (" +
               mib(limit) + ")");
  if (std::uint64_t(s.width) * s.height > c.limits().max_texel_buffer_elements)
    fail_input("render size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
               " has more pixels than this device's texel buffers hold (" +
               std::to_string(c.limits().max_texel_buffer_elements) + ")");
  if (std::uint64_t(f.size() / 3) * 32 > limit)
    fail_input("mesh has too many faces for one image's buffers on this device");
}

void check_views(std::span<const View> views) {
  if (views.empty()) fail_input("no views to render (B = 0)");
  for (std::size_t b = 0; b < views.size(); ++b) {
    const View& v = views[b];
    for (int i = 0; i < 16; ++i)
      if (!std::isfinite(v.T_camera_from_object[i]))
        fail_input("view " + std::to_string(b) + ": T_camera_from_object[" + std::to_string(i) +
                   "] is not finite");
    if (!std::isfinite(v.scale) || v.scale <= 0)
      fail_input("view " + std::to_string(b) + ": scale must be a positive finite number");
    const Intrinsics& k = v.K;
    if (!(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0 &&
          std::isfinite(k.cx) && std::isfinite(k.cy)))
      fail_input("view " + std::to_string(b) +
                 ": intrinsics need finite fx > 0, fy > 0, cx and cy");
  }
}

}  // namespace copvk
