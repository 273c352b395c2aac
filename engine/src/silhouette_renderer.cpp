#include "silhouette_renderer_impl.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "copvk/engine/error.h"
#include "dispatch_size.h"
#include "render_checks.h"

namespace copvk {

float SilhouetteRenderer::Impl::cutoff_distance(float sigma_px) {
  return sigma_px * std::log((1.0f - kCutoffProbability) / kCutoffProbability);
}

SilhouetteRenderer::Impl::Impl(const Context& c, std::span<const float> v,
                               std::span<const std::uint32_t> f, const RenderSettings& s)
    : ctx(c),
      settings(s),
      nv(static_cast<std::uint32_t>(v.size() / 3)),
      nf(static_cast<std::uint32_t>(f.size() / 3)),
      tile(tile_layout(c.limits().subgroup_size)),
      tiles_per_wg(std::max<std::uint32_t>(1, 64 / c.limits().subgroup_size)),
      tiles_x(div_up(s.width, tile.w)),
      tiles_y(div_up(s.height, tile.h)),
      k_split(
          std::max<std::uint32_t>(1, div_up(std::uint64_t(tiles_x) * tiles_y, kMaxTileRowsWork))),
      d_max(cutoff_distance(s.sigma_px)),
      topology(build_vertex_incidence(f, nv, kMaxIncidencePiece)),
      n_pieces(static_cast<std::uint32_t>(topology.pieces.size())),
      spec({c.limits().subgroup_size * tiles_per_wg, tile.w, tile.h, tiles_per_wg, nv, nf, s.width,
            s.height, tiles_x, tiles_y, k_split, n_pieces, tile.px}),
      project(c, "project_vertices", sizeof(RasterParams), spec, {{0, kF4}, {1, kF4}}),
      face_setup(c, "face_setup", sizeof(RasterParams), spec, {{0, kU4}, {1, kF4}}),
      bin_count(c, "bin_count", sizeof(RasterParams), spec, {{0, kF4}, {1, kU4}}),
      bin_fill(c, "bin_fill", sizeof(RasterParams), spec, {{0, kF4}, {1, kU4}, {2, kU1}, {4, kU1}}),
      bin_sort_step(c, "bin_sort_step", sizeof(SortStep), {}, {{0, kU1}, {1, kU1}, {2, kU2}}),
      bin_order(c, "bin_order", sizeof(RasterParams), spec,
                {{0, kU2}, {1, kU1}, {2, kF4}, {4, kU1}}),
      scan_reduce(c, "scan_reduce", sizeof(ScanParams), {}, {{0, kU1}}),
      scan_blocks(c, "scan_blocks", sizeof(ScanParams)),
      scan_apply(c, "scan_apply", sizeof(ScanParams), {}, {{1, kU1}, {2, kU1}}),
      loss_reduce(c, "mask_loss_reduce", sizeof(RasterParams), spec, {{0, kF2}}),
      face_gradients(c, "face_gradients", sizeof(RasterParams), spec, {{0, kU1}, {1, kF4}}),
      vertex_gradients(c, "vertex_gradients", sizeof(RasterParams), spec,
                       {{0, kU4}, {1, kU1}, {2, kU1}, {3, kF2}, {5, kF4}, {6, kF4}, {8, kF4}}),
      dispatch_args(c, "dispatch_args", sizeof(std::uint32_t), spec),
      tile_classify(c, "tile_classify", sizeof(RasterParams), spec, {{0, kU1}}),
      stream(c, s.timestamps) {
  vertices = Buffer(c, std::size_t(nv) * 16, MemoryUse::Upload);
  for (std::uint32_t i = 0; i < nv; ++i) {
    float* out = vertices.as<float>() + 4 * i;
    std::copy_n(v.data() + 3 * i, 3, out);
    out[3] = 0;
  }
  faces = Buffer(c, std::size_t(nf) * 16, MemoryUse::Upload);
  for (std::uint32_t i = 0; i < nf; ++i) {
    std::uint32_t* out = faces.as<std::uint32_t>() + 4 * i;
    std::copy_n(f.data() + 3 * i, 3, out);
    out[3] = 0;
  }
  pieces = upload(topology.pieces.data(), topology.pieces.size() * 16);
  incidence = upload(topology.incidence.data(), topology.incidence.size() * 4);
  vertex_pieces = upload(topology.vertex_pieces.data(), topology.vertex_pieces.size() * 4);
}

Buffer SilhouetteRenderer::Impl::upload(const void* data, std::size_t bytes) const {
  Buffer b(ctx, bytes, MemoryUse::Upload);
  std::memcpy(b.mapped(), data, bytes);
  return b;
}

const ComputePipeline& SilhouetteRenderer::Impl::variant(Variants& made, const char* shader,
                                                         const std::vector<std::uint32_t>& flags,
                                                         const TexelFormats& texels) {
  auto& slot = made[flags];
  if (!slot) {
    auto constants = spec;
    constants.insert(constants.end(), flags.begin(), flags.end());
    slot = std::make_unique<ComputePipeline>(ctx, shader, sizeof(RasterParams), constants, texels);
  }
  return *slot;
}

const ComputePipeline& SilhouetteRenderer::Impl::raster_forward(bool first_pass, bool with_loss) {
  return variant(forward_variants, "raster_forward", {first_pass, with_loss},
                 {{0, kU1}, {1, kF4}, {3, kU1}, {5, kU1}});
}

const ComputePipeline& SilhouetteRenderer::Impl::raster_fused(bool store_silhouette) {
  return variant(fused_variants, "raster_fused", {store_silhouette},
                 {{0, kU1}, {1, kF4}, {3, kU1}, {5, kF1}, {8, kU1}});
}

const ComputePipeline& SilhouetteRenderer::Impl::raster_backward(bool grad_from_image) {
  return variant(backward_variants, "raster_backward", {grad_from_image},
                 {{0, kU1}, {1, kF4}, {2, kF1}, {3, kU1}, {4, kF4}, {5, kF1}, {8, kU1}});
}

std::size_t SilhouetteRenderer::Impl::per_image_bytes() const {
  return std::max({std::size_t(pixels()) * 4, std::size_t(nf) * 32, std::size_t(nf) * k_split * 24,
                   std::size_t(nv) * 16, std::size_t(n_pieces) * 8,
                   std::size_t(tiles_x) * tiles_y * 8});
}

std::size_t SilhouetteRenderer::Impl::per_image_texels() const {
  return std::max({std::size_t(pixels()), std::size_t(tiles_x) * tiles_y * tile.lanes,
                   std::size_t(nf) * 2, std::size_t(nf) * k_split * 3, std::size_t(nv)});
}

void SilhouetteRenderer::Impl::run(Job job, std::span<const View> views,
                                   const MaskTargets::Packed* targets,
                                   std::span<const float> grad_image, MaskLossKind kind,
                                   bool want_silhouettes, MaskLossResult& out) {
  check_views(views);
  const std::size_t B = views.size();
  if (job == Job::MaskLoss) {
    if (targets->width != settings.width || targets->height != settings.height ||
        !(targets->tile == tile))
      fail_input("mask targets were prepared for " + std::to_string(targets->width) + "x" +
                 std::to_string(targets->height) + " images; this renderer draws " +
                 std::to_string(settings.width) + "x" + std::to_string(settings.height));
    if (targets->images != B)
      fail_input("mask targets hold " + std::to_string(targets->images) +
                 " images; expected one per view, " + std::to_string(B));
  }
  if (job == Job::GradImage && grad_image.size() != B * pixels())
    fail_input("dL/dS holds " + std::to_string(grad_image.size()) +
               " values; expected B x H x W = " + std::to_string(B * pixels()));
  stats = RenderStats{};
  stats.images = B;
  stats.tile_pixels = tile.w * tile.h;
  if (want_silhouettes) out.silhouettes.assign(B * pixels(), 0.0f);
  if (job != Job::Forward) {
    out.grad_vertices.assign(B * std::size_t(nv) * 3, 0.0f);
    out.loss.assign(job == Job::MaskLoss ? B : 0, 0.0f);
  }
  const std::size_t limit = ctx.limits().max_storage_buffer_range;
  const std::size_t texel_limit = ctx.limits().max_texel_buffer_elements;
  std::size_t chunk = std::min<std::size_t>(
      {B, settings.max_chunk_images, std::max<std::size_t>(1, limit / per_image_bytes()),
       std::max<std::size_t>(1, texel_limit / per_image_texels())});
  for (std::size_t first = 0; first < B;) {
    std::size_t n = std::min(chunk, B - first);
    Chunk c;
    c.job = job;
    c.views = views.subspan(first, n);
    c.targets = targets;
    c.grad_image = grad_image;
    c.kind = kind;
    c.want_silhouettes = want_silhouettes;
    c.first = first;
    if (run_chunk(c, out)) {
      first += n;
      ++stats.chunks;
    } else if (n > 1) {
      chunk = n / 2;
    } else {
      fail_device("view " + std::to_string(first) +
                  " bins more (face, tile) pairs than fit the "
                  "device's " +
                  mib(limit) + " storage buffers; lower the render size");
    }
  }
}

MaskTargets SilhouetteRenderer::Impl::prepare_targets(std::span<const std::uint8_t> labels) const {
  if (labels.empty() || labels.size() % pixels() != 0)
    fail_input("labels hold " + std::to_string(labels.size()) +
               " values; expected a non-zero multiple of H x W = " + std::to_string(pixels()));
  auto packed = std::make_unique<MaskTargets::Packed>();
  packed->width = settings.width;
  packed->height = settings.height;
  packed->tile = tile;
  packed->images = labels.size() / pixels();
  const std::size_t per_image = std::size_t(tiles_x) * tiles_y;
  packed->words.resize(packed->images * per_image * tile.lanes);
  packed->tile_objects.resize(packed->images * per_image);
  if (!pack_labels(tile, settings.width, settings.height, labels.data(),
                   static_cast<std::uint32_t>(packed->images), packed->words.data(),
                   packed->tile_objects.data()))
    fail_bad_label(labels);
  packed->image_objects.assign(packed->images, 0);
  for (std::size_t b = 0; b < packed->images; ++b)
    for (std::size_t i = 0; i < per_image; ++i)
      packed->image_objects[b] += packed->tile_objects[b * per_image + i];
  return MaskTargets(std::move(packed));
}

[[noreturn]] void SilhouetteRenderer::Impl::fail_bad_label(std::span<const std::uint8_t> labels) {
  std::size_t i = 0;
  while (i + 1 < labels.size() && labels[i] <= 2) ++i;
  fail_input("label " + std::to_string(int(labels[i])) + " at pixel " + std::to_string(i) +
             " is not 0 (background), 1 (object) or 2 (ignored)");
}

std::vector<double> object_frame_gradients(const View& view, std::span<const float> grad_camera) {
  const auto& T = view.T_camera_from_object;
  std::vector<double> out(grad_camera.size());
  for (std::size_t v = 0; v + 2 < grad_camera.size(); v += 3)
    for (int c = 0; c < 3; ++c)
      out[v + c] = double(view.scale) *
                   (double(T[c]) * grad_camera[v] + double(T[4 + c]) * grad_camera[v + 1] +
                    double(T[8 + c]) * grad_camera[v + 2]);
  return out;
}

SilhouetteRenderer::SilhouetteRenderer(const Context& context, std::span<const float> vertices,
                                       std::span<const std::uint32_t> faces,
                                       const RenderSettings& settings) {
  check_mesh(context, vertices, faces, settings);
  impl_ = std::make_unique<Impl>(context, vertices, faces, settings);
}

SilhouetteRenderer::~SilhouetteRenderer() = default;

std::uint32_t SilhouetteRenderer::vertex_count() const { return impl_->nv; }
std::uint32_t SilhouetteRenderer::face_count() const { return impl_->nf; }
const RenderSettings& SilhouetteRenderer::settings() const { return impl_->settings; }

void SilhouetteRenderer::set_sigma(float sigma_px) {
  if (!(std::isfinite(sigma_px) && sigma_px > 0)) fail_input("sigma must be a positive number");
  impl_->settings.sigma_px = sigma_px;
  impl_->d_max = Impl::cutoff_distance(sigma_px);
}
const RenderStats& SilhouetteRenderer::stats() const { return impl_->stats; }

std::vector<float> SilhouetteRenderer::render(std::span<const View> views) {
  MaskLossResult out;
  impl_->run(Impl::Job::Forward, views, {}, {}, MaskLossKind::Normalized, true, out);
  return std::move(out.silhouettes);
}

MaskTargets SilhouetteRenderer::prepare_targets(std::span<const std::uint8_t> labels) const {
  return impl_->prepare_targets(labels);
}

SilhouetteRenderer::MaskLossResult SilhouetteRenderer::mask_loss(std::span<const View> views,
                                                                 const MaskTargets& targets,
                                                                 MaskLossKind kind,
                                                                 bool keep_silhouettes) {
  MaskLossResult out;
  impl_->run(Impl::Job::MaskLoss, views, &targets.packed(), {}, kind, keep_silhouettes, out);
  return out;
}

SilhouetteRenderer::MaskLossResult SilhouetteRenderer::mask_loss(
    std::span<const View> views, std::span<const std::uint8_t> labels, MaskLossKind kind,
    bool keep_silhouettes) {
  check_views(views);
  if (labels.size() != views.size() * impl_->pixels())
    fail_input("labels hold " + std::to_string(labels.size()) +
               " values; expected B x H x W = " + std::to_string(views.size() * impl_->pixels()));
  return mask_loss(views, prepare_targets(labels), kind, keep_silhouettes);
}

MaskTargets::MaskTargets(std::unique_ptr<const Packed> packed) : packed_(std::move(packed)) {}
MaskTargets::~MaskTargets() = default;
MaskTargets::MaskTargets(MaskTargets&&) noexcept = default;
MaskTargets& MaskTargets::operator=(MaskTargets&&) noexcept = default;
std::size_t MaskTargets::images() const { return packed_->images; }

std::vector<float> SilhouetteRenderer::backward(std::span<const View> views,
                                                std::span<const float> grad_silhouettes) {
  MaskLossResult out;
  impl_->run(Impl::Job::GradImage, views, {}, grad_silhouettes, MaskLossKind::Normalized, false,
             out);
  return std::move(out.grad_vertices);
}

}  // namespace copvk
