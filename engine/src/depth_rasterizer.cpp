#include "copvk/engine/depth_rasterizer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "buffer.h"
#include "command_stream.h"
#include "compute_pipeline.h"
#include "copvk/engine/error.h"
#include "dispatch_size.h"

namespace copvk {
namespace {

// Mirrors the push constants of shaders/depth_raster.comp.
struct DepthRasterParams {
  float fx, fy, cx, cy;
  std::uint32_t width, height, n_faces, mode;
  float near_z;
};

constexpr std::uint32_t kRasterGroup = 64, kModeDepth = 0, kModeFace = 1;
constexpr std::uint32_t kFarBits = 0x7f800000u;  // +infinity

}  // namespace

struct DepthRasterizer::Impl {
  Impl(const Context& context, std::uint32_t width, std::uint32_t height, float near_z)
      : context_(context),
        width_(width),
        height_(height),
        near_z_(near_z),
        pipeline_(context, "depth_raster", sizeof(DepthRasterParams)),
        stream_(context),
        depth_(context, std::size_t(width) * height * 4, MemoryUse::Readback),
        face_(context, std::size_t(width) * height * 4, MemoryUse::Readback) {}

  DepthImage render(std::span<const float> vertices, std::span<const std::uint32_t> faces,
                    const Intrinsics& K);

  const Context& context_;
  std::uint32_t width_, height_;
  float near_z_;
  ComputePipeline pipeline_;
  CommandStream stream_;
  Buffer depth_, face_;
};

DepthRasterizer::DepthRasterizer(const Context& context, std::uint32_t width, std::uint32_t height,
                                 float near_z) {
  if (width == 0 || height == 0) fail_input("depth rasterizer: the image size must be non-zero");
  impl_ = std::make_unique<Impl>(context, width, height, near_z);
}

DepthRasterizer::~DepthRasterizer() = default;

DepthImage DepthRasterizer::render(std::span<const float> vertices,
                                   std::span<const std::uint32_t> faces, const Intrinsics& K) {
  return impl_->render(vertices, faces, K);
}

DepthImage DepthRasterizer::Impl::render(std::span<const float> vertices,
                                         std::span<const std::uint32_t> faces,
                                         const Intrinsics& K) {
  const std::size_t nv = vertices.size() / 3, nf = faces.size() / 3;
  if (vertices.size() % 3 != 0 || faces.size() % 3 != 0)
    fail_input("depth rasterizer: vertices and faces must come in threes");
  for (std::uint32_t i : faces)
    if (i >= nv)
      fail_input("depth rasterizer: face index " + std::to_string(i) + " >= " + std::to_string(nv) +
                 " vertices");
  for (float x : vertices)
    if (!std::isfinite(x)) fail_input("depth rasterizer: a vertex is not finite");

  const std::size_t pixels = std::size_t(width_) * height_;
  DepthImage image;
  image.width = width_;
  image.height = height_;
  image.face.assign(pixels, DepthImage::kNoFace);
  image.depth.assign(pixels, std::numeric_limits<float>::infinity());
  if (nf == 0) return image;

  Buffer vertex_buf(context_, std::max<std::size_t>(nv, 1) * 16, MemoryUse::Upload);
  float* v = vertex_buf.as<float>();
  for (std::size_t i = 0; i < nv; ++i) {
    std::copy_n(vertices.data() + 3 * i, 3, v + 4 * i);
    v[4 * i + 3] = 0;
  }
  Buffer face_buf(context_, faces.size() * 4, MemoryUse::Upload);
  std::memcpy(face_buf.mapped(), faces.data(), faces.size() * 4);

  const std::uint32_t groups = div_up(nf, kRasterGroup);
  const std::uint32_t max_x = context_.limits().max_workgroup_count[0];
  const std::uint32_t gx = std::min(groups, max_x), gy = div_up(groups, gx);
  DepthRasterParams p{
      K.fx, K.fy, K.cx, K.cy, width_, height_, static_cast<std::uint32_t>(nf), kModeDepth, near_z_};
  stream_.begin();
  stream_.fill(depth_, kFarBits, pixels * 4);
  stream_.fill(face_, DepthImage::kNoFace, pixels * 4);
  stream_.dispatch(pipeline_, {&vertex_buf, &face_buf, &depth_, &face_}, &p, gx, gy);
  DepthRasterParams q = p;
  q.mode = kModeFace;
  stream_.dispatch(pipeline_, {&vertex_buf, &face_buf, &depth_, &face_}, &q, gx, gy);
  stream_.submit_and_wait();

  const std::uint32_t* depth_bits = depth_.as<std::uint32_t>();
  std::memcpy(image.face.data(), face_.mapped(), pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) image.depth[i] = std::bit_cast<float>(depth_bits[i]);
  return image;
}

}  // namespace copvk
