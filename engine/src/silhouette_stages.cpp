#include <algorithm>
#include <cmath>
#include <cstring>

#include "copvk/engine/error.h"
#include "dispatch_size.h"
#include "silhouette_renderer_impl.h"

namespace copvk {

const Buffer& SilhouetteRenderer::Impl::grown(Scratch& s, std::size_t bytes) {
  if (s.buffer.size() < bytes || !s.buffer.handle())
    s.buffer = Buffer(ctx, std::max<std::size_t>(bytes, 4), s.use);
  return s.buffer;
}

SilhouetteRenderer::Impl::RasterParams SilhouetteRenderer::Impl::params(
    std::uint32_t n_images) const {
  RasterParams p{};
  p.n_images = n_images;
  p.inv_sigma = 1.0f / settings.sigma_px;
  p.d_max = d_max;
  p.r_max = std::sqrt(d_max) + 0.05f;  // margin keeps binning conservative under rounding
  p.near_z = settings.near_z;
  return p;
}

void SilhouetteRenderer::Impl::dispatch_threads(const ComputePipeline& pipe,
                                                std::initializer_list<const Buffer*> bufs,
                                                const void* push, std::uint64_t threads,
                                                std::uint32_t per_group) {
  std::uint64_t groups = (threads + per_group - 1) / per_group;
  if (groups == 0) return;
  std::uint32_t gx = static_cast<std::uint32_t>(std::min<std::uint64_t>(groups, 65535));
  std::uint32_t gy = div_up(groups, gx);
  stream.dispatch(pipe, bufs, push, gx, gy);
}

void SilhouetteRenderer::Impl::scan(const Buffer& data, std::uint32_t n, std::uint32_t result_index,
                                    const Buffer& results, ScanScratch& scratch) {
  ScanParams sp{n, div_up(n, kScanBlock), result_index};
  const Buffer& sums = grown(scratch.sums, std::size_t(sp.n_blocks) * 4);
  const Buffer& maxima = grown(scratch.maxima, std::size_t(sp.n_blocks) * 4);
  dispatch_threads(scan_reduce, {&data, &sums, &maxima}, &sp, std::uint64_t(sp.n_blocks) * kThreads,
                   kThreads);
  stream.dispatch(scan_blocks, {&sums, &maxima, &data, &results}, &sp, 1);
  dispatch_threads(scan_apply, {&data, &sums, &data}, &sp, std::uint64_t(sp.n_blocks) * kThreads,
                   kThreads);
}

void SilhouetteRenderer::Impl::sort_long_lists(std::uint32_t padded, const Buffer& tile_offset,
                                               const Buffer& long_tiles, const Buffer& tile_keys,
                                               const Buffer& long_args) {
  for (std::uint32_t block_log2 = 1; (1u << block_log2) <= padded; ++block_log2) {
    SortStep first{block_log2, 0};
    stream.dispatch_indirect(bin_sort_step, {&tile_offset, &long_tiles, &tile_keys, &tile_keys},
                             &first, long_args);
    for (std::uint32_t distance_log2 = block_log2 - 1; distance_log2-- > 0;) {
      SortStep next{0, distance_log2};
      stream.dispatch_indirect(bin_sort_step, {&tile_offset, &long_tiles, &tile_keys, &tile_keys},
                               &next, long_args);
    }
  }
}

void SilhouetteRenderer::Impl::add_timings() {
  for (const auto& timing : stream.timings()) {
    // A named copy: clang 14 cannot capture a structured binding in a lambda.
    const auto& name = timing.first;
    auto it = std::find_if(stats.gpu_ms.begin(), stats.gpu_ms.end(),
                           [&](const auto& e) { return e.first == name; });
    if (it == stats.gpu_ms.end())
      stats.gpu_ms.emplace_back(name, timing.second);
    else
      it->second += timing.second;
  }
}

float SilhouetteRenderer::Impl::gradient_scale(std::uint32_t object_pixels, MaskLossKind kind) {
  if (kind == MaskLossKind::SumOfSquares) return 2.0f;
  return 2.0f / (float(object_pixels) + 1e-7f);
}

bool SilhouetteRenderer::Impl::bin(Chunk& c) {
  BinScratch& b = bin_scratch;
  const Buffer& view_buf = grown(b.views, std::size_t(c.n) * kViewFloats * 4);
  for (std::uint32_t i = 0; i < c.n; ++i) {
    float* o = view_buf.as<float>() + i * kViewFloats;
    std::copy(c.views[i].T_camera_from_object.begin(), c.views[i].T_camera_from_object.end(), o);
    const Intrinsics& k = c.views[i].K;
    const float extra[8] = {k.fx, k.fy, k.cx, k.cy, c.views[i].scale, 0, 0, 0};
    std::copy(extra, extra + 8, o + 16);
  }
  const Buffer& projected = grown(b.projected, std::size_t(c.n) * nv * 16);
  const Buffer& face_data = grown(b.face_data, std::size_t(c.n) * nf * 32);
  const Buffer& face_rect = grown(b.face_rect, std::size_t(c.n) * nf * 16);
  const Buffer& tile_offset = grown(b.tile_offset, (std::size_t(c.tiles) + 1) * 4);
  const Buffer& entry_offset = grown(b.entry_offset, (std::size_t(c.face_slots) + 1) * 4);
  const Buffer& totals = grown(b.totals, 16);

  stream.begin();
  stream.fill(tile_offset, 0, (std::size_t(c.tiles) + 1) * 4);
  dispatch_threads(project, {&vertices, &view_buf, &projected}, &c.p, std::uint64_t(c.n) * nv,
                   kThreads);
  dispatch_threads(face_setup, {&faces, &projected, &face_data, &face_rect}, &c.p,
                   std::uint64_t(c.n) * nf, kThreads);
  dispatch_threads(bin_count, {&face_data, &face_rect, &tile_offset, &entry_offset}, &c.p,
                   c.face_slots, kThreads);
  scan(entry_offset, c.face_slots, 0, totals, b.entry_scan);
  scan(tile_offset, c.tiles, 2, totals, b.tile_scan);
  stream.submit_and_wait();
  add_timings();
  c.entries = totals.as<std::uint32_t>()[0];
  c.max_list = totals.as<std::uint32_t>()[3];
  // Entries live in storage buffers (32 bytes each) read as two rgba32f texels.
  return c.entries * 32 <= ctx.limits().max_storage_buffer_range &&
         c.entries * 2 <= ctx.limits().max_texel_buffer_elements;
}

void SilhouetteRenderer::Impl::order(const Chunk& c) {
  const BinScratch& b = bin_scratch;
  OrderScratch& o = order_scratch;
  const Buffer &face_data = b.face_data.buffer, &face_rect = b.face_rect.buffer,
               &tile_offset = b.tile_offset.buffer, &entry_offset = b.entry_offset.buffer;
  const Buffer& tile_cursor = grown(o.tile_cursor, std::size_t(c.tiles) * 4);
  const Buffer& tile_list = grown(o.tile_list, c.entries * 32);
  const Buffer& tile_keys = grown(o.tile_keys, c.entries * 8);
  const Buffer& active = grown(o.active_tiles, (std::size_t(c.tiles) + 1) * 4);
  const Buffer& args = grown(o.dispatch_args, 16);
  const Buffer& long_tiles = grown(o.long_tiles, (std::size_t(c.tiles) + 1) * 4);
  const Buffer& long_args = grown(o.long_dispatch_args, 16);
  stream.fill(tile_cursor, 0, std::size_t(c.tiles) * 4);
  stream.fill(active, 0, 4);  // the counts; the lists are written up to them
  stream.fill(long_tiles, 0, 4);
  dispatch_threads(tile_classify, {&tile_offset, &active, &long_tiles}, &c.p, c.tiles, kThreads);
  // A bitonic sort of lists up to `padded` long, its comparator pairs over x.
  std::uint32_t padded = 1;
  while (padded < c.max_list) padded *= 2;
  const std::uint32_t pair_groups = div_up(std::max<std::uint32_t>(padded / 2, 1), kThreads);
  stream.dispatch(dispatch_args, {&active, &args, &long_tiles, &long_args}, &pair_groups, 1);
  dispatch_threads(bin_fill,
                   {&face_data, &face_rect, &tile_offset, &tile_cursor, &entry_offset, &tile_keys},
                   &c.p, c.face_slots, kThreads);
  if (c.max_list > kRankedListLength)
    sort_long_lists(padded, tile_offset, long_tiles, tile_keys, long_args);
  stream.dispatch_indirect(bin_order, {&tile_keys, &tile_offset, &face_data, &tile_list, &active},
                           &c.p, args);
}

void SilhouetteRenderer::Impl::prepare_gradients(const Chunk& c) {
  GradientScratch& g = gradient_scratch;
  grown(g.image_loss, std::size_t(c.n) * 16);
  stream.fill(grown(g.entry_grad, c.entries * 32), 0, c.entries * 32);
  grown(g.vertex_grad, std::size_t(c.n) * nv * 16);
  std::memset(grown(g.status, 16).mapped(), 0, 16);
}

void SilhouetteRenderer::Impl::raster(const Chunk& c) {
  const Buffer& tile_offset = bin_scratch.tile_offset.buffer;
  const Buffer &tile_list = order_scratch.tile_list.buffer,
               &active = order_scratch.active_tiles.buffer,
               &args = order_scratch.dispatch_args.buffer;
  RasterScratch& r = raster_scratch;
  GradientScratch& g = gradient_scratch;
  const Buffer& transmit = grown(r.transmit, c.px * 4);
  const Buffer& labels = grown(r.labels, std::size_t(c.tiles) * tile.lanes * 4);
  // Written by the host with every tile's loss partials for S = 0, then by the raster passes
  // for the tiles they cover.
  const Buffer& tile_partials = grown(r.tile_partials, std::size_t(c.tiles) * 8);
  if (c.job == Job::MaskLoss) {
    const std::size_t first_tile = c.first * tiles_x * tiles_y;
    std::memcpy(labels.mapped(), c.targets->words.data() + first_tile * tile.lanes,
                std::size_t(c.tiles) * tile.lanes * 4);
    const std::uint32_t* objects = c.targets->tile_objects.data() + first_tile;
    float* partials = tile_partials.as<float>();
    for (std::uint32_t i = 0; i < c.tiles; ++i)
      partials[2 * i] = partials[2 * i + 1] = float(objects[i]);
  }
  if (c.want_silhouettes) stream.fill(transmit, 0x3f800000u, c.px * 4);  // 1 - S = 1: nothing
  const bool gradients = c.job != Job::Forward;
  const Buffer* entry_grad = gradients ? &g.entry_grad.buffer : nullptr;
  const Buffer* status = gradients ? &g.status.buffer : nullptr;
  RasterParams p = c.p;
  if (c.fused) {
    const Buffer& scale = grown(r.image_scale, std::size_t(c.n) * 4);
    for (std::uint32_t b = 0; b < c.n; ++b)
      scale.as<float>()[b] = gradient_scale(c.targets->image_objects[c.first + b], c.kind);
    p.seg_begin = 0;
    p.seg_end = settings.max_list_pass;
    stream.dispatch_indirect(raster_fused(c.want_silhouettes),
                             {&tile_offset, &tile_list, &transmit, &labels, &tile_partials, &scale,
                              entry_grad, status, &active},
                             &p, args);
  } else {
    for (std::uint32_t s = 0; s < c.passes; ++s) {
      p.seg_begin = s * settings.max_list_pass;
      p.seg_end = p.seg_begin + settings.max_list_pass;
      stream.dispatch_indirect(
          raster_forward(s == 0, c.job == Job::MaskLoss),
          {&tile_offset, &tile_list, &transmit, &labels, &tile_partials, &active}, &p, args);
    }
  }
  if (c.want_silhouettes) stream.copy(transmit, grown(r.silhouettes, c.px * 4), c.px * 4);
  if (c.job == Job::MaskLoss) {
    p.mode = c.kind == MaskLossKind::Normalized ? 0 : 1;
    dispatch_threads(loss_reduce, {&tile_partials, &g.image_loss.buffer}, &p, c.n, 1);
  }
  if (!gradients || c.fused) return;
  const Buffer& grad_image = grown(r.grad_image, c.job == Job::GradImage ? c.px * 4 : 4);
  if (c.job == Job::GradImage)
    std::memcpy(grad_image.mapped(), c.grad_image.data() + c.first * pixels(), c.px * 4);
  for (std::uint32_t s = 0; s < c.passes; ++s) {
    p.seg_begin = s * settings.max_list_pass;
    p.seg_end = p.seg_begin + settings.max_list_pass;
    stream.dispatch_indirect(raster_backward(c.job == Job::GradImage),
                             {&tile_offset, &tile_list, &transmit, &labels, &g.image_loss.buffer,
                              &grad_image, entry_grad, status, &active},
                             &p, args);
  }
}

void SilhouetteRenderer::Impl::vertex_gradients_of(const Chunk& c) {
  GradientScratch& g = gradient_scratch;
  const Buffer &entry_offset = bin_scratch.entry_offset.buffer,
               &projected = bin_scratch.projected.buffer, &view_buf = bin_scratch.views.buffer;
  const Buffer& face_grad = grown(g.face_grad, std::size_t(c.face_slots) * 24);
  const Buffer& piece_grad = grown(g.piece_grad, std::size_t(c.n) * n_pieces * 8);
  RasterParams p = c.p;
  dispatch_threads(face_gradients, {&entry_offset, &g.entry_grad.buffer, &face_grad}, &p,
                   c.face_slots, kThreads);
  const std::initializer_list<const Buffer*> buffers = {
      &pieces,    &incidence, &vertex_pieces,        &face_grad,          &piece_grad,
      &projected, &view_buf,  &g.vertex_grad.buffer, &g.image_loss.buffer};
  p.mode = 0;
  dispatch_threads(vertex_gradients, buffers, &p, std::uint64_t(c.n) * n_pieces, kThreads);
  p.mode = c.job == Job::MaskLoss ? 2 : 1;
  dispatch_threads(vertex_gradients, buffers, &p, std::uint64_t(c.n) * nv, kThreads);
}

void SilhouetteRenderer::Impl::read_back(const Chunk& c, MaskLossResult& out) {
  const GradientScratch& g = gradient_scratch;
  if (c.job != Job::Forward && g.status.buffer.as<std::uint32_t>()[0] != 0)
    fail_device("the device ran the backward pass with a subgroup size other than the " +
                std::to_string(ctx.limits().subgroup_size) + " it reports");
  if (c.want_silhouettes) {
    const float* t = raster_scratch.silhouettes.buffer.as<float>();
    float* o = out.silhouettes.data() + c.first * pixels();
    for (std::size_t i = 0; i < c.px; ++i) o[i] = 1.0f - t[i];
  }
  if (c.job == Job::MaskLoss)
    for (std::uint32_t b = 0; b < c.n; ++b)
      out.loss[c.first + b] = g.image_loss.buffer.as<float>()[4 * b];
  if (c.job != Job::Forward) {
    const float* v = g.vertex_grad.buffer.as<float>();
    float* o = out.grad_vertices.data() + c.first * std::size_t(nv) * 3;
    for (std::size_t i = 0; i < std::size_t(c.n) * nv; ++i)
      for (int k = 0; k < 3; ++k) o[3 * i + k] = v[4 * i + k];
  }
}

bool SilhouetteRenderer::Impl::run_chunk(Chunk c, MaskLossResult& out) {
  c.n = static_cast<std::uint32_t>(c.views.size());
  c.tiles = c.n * tiles_x * tiles_y;
  c.face_slots = c.n * nf * k_split;
  c.px = std::size_t(c.n) * pixels();
  c.p = params(c.n);
  if (!bin(c)) return false;
  stats.list_entries += c.entries;
  stats.max_tile_list = std::max(stats.max_tile_list, c.max_list);
  c.passes = std::max<std::uint32_t>(1, div_up(c.max_list, settings.max_list_pass));
  c.fused = c.job == Job::MaskLoss && c.passes == 1;
  stream.begin();
  order(c);
  if (c.job != Job::Forward) prepare_gradients(c);
  raster(c);
  if (c.job != Job::Forward) vertex_gradients_of(c);
  stream.submit_and_wait();
  add_timings();
  read_back(c, out);
  return true;
}

}  // namespace copvk
