#include "copvk/engine/silhouette_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "buffer.h"
#include "command_stream.h"
#include "compute_pipeline.h"
#include "copvk/engine/error.h"
#include "dispatch_size.h"
#include "mesh_topology.h"
#include "render_checks.h"
#include "tile_layout.h"

namespace copvk {
namespace {

// Mirrors shaders/raster_params.glsl.
struct RasterParams {
  std::uint32_t n_images;
  float inv_sigma, d_max, r_max, near_z;
  std::uint32_t seg_begin, seg_end, mode;
};
static_assert(sizeof(RasterParams) == 32);

// Mirrors the push constants of shaders/bin_sort_step.comp.
struct SortStep {
  std::uint32_t block_log2, distance_log2;
};

// Mirrors shaders/scan_params.glsl.
struct ScanParams {
  std::uint32_t n, n_blocks, result_index;
};
constexpr std::uint32_t kScanBlock = 2048;
constexpr std::uint32_t kThreads = 256;
constexpr std::uint32_t kMaxTileRowsWork = 16384;  // tiles one binning invocation may visit
constexpr std::uint32_t kMaxIncidencePiece = 2048;
constexpr std::uint32_t kViewFloats = 24;
constexpr std::uint32_t kRankedListLength = 1024;  // mirrors shaders/list_order.glsl
constexpr float kCutoffProbability = 1e-4f;        // outside faces below it are skipped (method.md)

enum class Job { Forward, MaskLoss, GradImage };

// Texel formats of the read-only bindings (shaders declare them as samplerBuffer/usamplerBuffer).
constexpr VkFormat kF1 = VK_FORMAT_R32_SFLOAT, kF2 = VK_FORMAT_R32G32_SFLOAT,
                   kF4 = VK_FORMAT_R32G32B32A32_SFLOAT, kU1 = VK_FORMAT_R32_UINT,
                   kU2 = VK_FORMAT_R32G32_UINT, kU4 = VK_FORMAT_R32G32B32A32_UINT;

// The squared distance beyond which a face's probability falls under kCutoffProbability.
float cutoff_distance(float sigma_px) {
  return sigma_px * std::log((1.0f - kCutoffProbability) / kCutoffProbability);
}

}  // namespace

struct SilhouetteRenderer::Impl {
  const Context& ctx;
  RenderSettings settings;
  std::uint32_t nv, nf;
  TileLayout tile;
  std::uint32_t tiles_per_wg, tiles_x, tiles_y, k_split;
  float d_max;
  VertexIncidence topology;
  std::uint32_t n_pieces;
  std::vector<std::uint32_t> spec;  // mirrors the constant_ids of the shaders
  RenderStats stats;

  Buffer vertices, faces, pieces, incidence, vertex_pieces;

  ComputePipeline project, face_setup, bin_count, bin_fill, bin_sort_step, bin_order, scan_reduce,
      scan_blocks, scan_apply, loss_reduce, face_gradients, vertex_gradients, dispatch_args;
  std::map<std::pair<std::string, std::vector<std::uint32_t>>, std::unique_ptr<ComputePipeline>>
      variants;
  CommandStream stream;

  // Per-chunk buffers, grown on demand and kept.
  std::map<std::string, Buffer> pool;

  Impl(const Context& c, std::span<const float> v, std::span<const std::uint32_t> f,
       const RenderSettings& s)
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
        spec({c.limits().subgroup_size * tiles_per_wg, tile.w, tile.h, tiles_per_wg, nv, nf,
              s.width, s.height, tiles_x, tiles_y, k_split, n_pieces, tile.px}),
        project(c, "project_vertices", sizeof(RasterParams), spec, {{0, kF4}, {1, kF4}}),
        face_setup(c, "face_setup", sizeof(RasterParams), spec, {{0, kU4}, {1, kF4}}),
        bin_count(c, "bin_count", sizeof(RasterParams), spec, {{0, kF4}, {1, kU4}}),
        bin_fill(c, "bin_fill", sizeof(RasterParams), spec,
                 {{0, kF4}, {1, kU4}, {2, kU1}, {4, kU1}}),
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

  Buffer upload(const void* data, std::size_t bytes) const {
    Buffer b(ctx, bytes, MemoryUse::Upload);
    std::memcpy(b.mapped(), data, bytes);
    return b;
  }

  // A raster shader specialised with constants 13, 14, ... (its variant flags); made on first
  // use and kept.
  const ComputePipeline& variant(const std::string& shader, const std::vector<std::uint32_t>& flags,
                                 const TexelFormats& texels) {
    auto& slot = variants[{shader, flags}];
    if (!slot) {
      auto constants = spec;
      constants.insert(constants.end(), flags.begin(), flags.end());
      slot =
          std::make_unique<ComputePipeline>(ctx, shader, sizeof(RasterParams), constants, texels);
    }
    return *slot;
  }
  const ComputePipeline& raster_forward(bool first_pass, bool with_loss) {
    return variant("raster_forward", {first_pass, with_loss},
                   {{0, kU1}, {1, kF4}, {3, kU1}, {5, kU1}});
  }
  const ComputePipeline& raster_fused(bool store_silhouette) {
    return variant("raster_fused", {store_silhouette},
                   {{0, kU1}, {1, kF4}, {3, kU1}, {5, kF1}, {8, kU1}});
  }
  const ComputePipeline& raster_backward(bool grad_from_image) {
    return variant("raster_backward", {grad_from_image},
                   {{0, kU1}, {1, kF4}, {2, kF1}, {3, kU1}, {4, kF4}, {5, kF1}, {8, kU1}});
  }
  const ComputePipeline& tile_classify() { return variant("tile_classify", {}, {{0, kU1}}); }

  const Buffer& buffer(const std::string& name, std::size_t bytes, MemoryUse use) {
    Buffer& b = pool[name];
    if (b.size() < bytes || !b.handle()) b = Buffer(ctx, std::max<std::size_t>(bytes, 4), use);
    return b;
  }

  std::uint32_t pixels() const { return settings.width * settings.height; }

  // Largest per-image footprint of any chunk buffer, which bounds the images per chunk.
  std::size_t per_image_bytes() const {
    return std::max({std::size_t(pixels()) * 4, std::size_t(nf) * 32,
                     std::size_t(nf) * k_split * 24, std::size_t(nv) * 16,
                     std::size_t(n_pieces) * 8, std::size_t(tiles_x) * tiles_y * 8});
  }

  // Most texels any per-image slice of a chunk buffer read through a texel view holds (the list
  // entries are checked once counted).
  std::size_t per_image_texels() const {
    return std::max({std::size_t(pixels()), std::size_t(tiles_x) * tiles_y * tile.lanes,
                     std::size_t(nf) * 2, std::size_t(nf) * k_split * 3, std::size_t(nv)});
  }

  RasterParams params(std::uint32_t n_images) const {
    RasterParams p{};
    p.n_images = n_images;
    p.inv_sigma = 1.0f / settings.sigma_px;
    p.d_max = d_max;
    p.r_max = std::sqrt(d_max) + 0.05f;  // margin keeps binning conservative under rounding
    p.near_z = settings.near_z;
    return p;
  }

  void dispatch_threads(const ComputePipeline& pipe, std::initializer_list<const Buffer*> bufs,
                        const void* push, std::uint64_t threads, std::uint32_t per_group) {
    std::uint64_t groups = (threads + per_group - 1) / per_group;
    if (groups == 0) return;
    std::uint32_t gx = static_cast<std::uint32_t>(std::min<std::uint64_t>(groups, 65535));
    std::uint32_t gy = div_up(groups, gx);
    stream.dispatch(pipe, bufs, push, gx, gy);
  }

  void scan(const Buffer& data, std::uint32_t n, std::uint32_t result_index, const Buffer& results,
            const std::string& tag) {
    ScanParams sp{n, div_up(n, kScanBlock), result_index};
    const Buffer& sums =
        buffer(tag + ".block_sums", std::size_t(sp.n_blocks) * 4, MemoryUse::Device);
    const Buffer& maxima =
        buffer(tag + ".block_max", std::size_t(sp.n_blocks) * 4, MemoryUse::Device);
    dispatch_threads(scan_reduce, {&data, &sums, &maxima}, &sp,
                     std::uint64_t(sp.n_blocks) * kThreads, kThreads);
    stream.dispatch(scan_blocks, {&sums, &maxima, &data, &results}, &sp, 1);
    dispatch_threads(scan_apply, {&data, &sums, &data}, &sp, std::uint64_t(sp.n_blocks) * kThreads,
                     kThreads);
  }

  // Sorts the keys of every list longer than kRankedListLength by face: bitonic merges of
  // blocks of 2, 4, ..., `padded` keys, each a first step that pairs a block's ends and then
  // steps at halving distances, every step one dispatch over all long lists.
  void sort_long_lists(std::uint32_t padded, const Buffer& tile_offset, const Buffer& long_tiles,
                       const Buffer& tile_keys, const Buffer& long_args) {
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

  void add_timings() {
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

  void run(Job job, std::span<const View> views, const MaskTargets::Packed* targets,
           std::span<const float> grad_image, MaskLossKind kind, bool want_silhouettes,
           MaskLossResult& out) {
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
      if (run_chunk(job, views.subspan(first, n), targets, grad_image, kind, want_silhouettes,
                    first, out)) {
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

  MaskTargets prepare_targets(std::span<const std::uint8_t> labels) const {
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

  // Labels are checked while they are packed, which saves a pass over them; this finds the
  // first bad one for the message.
  [[noreturn]] static void fail_bad_label(std::span<const std::uint8_t> labels) {
    std::size_t i = 0;
    while (i + 1 < labels.size() && labels[i] <= 2) ++i;
    fail_input("label " + std::to_string(int(labels[i])) + " at pixel " + std::to_string(i) +
               " is not 0 (background), 1 (object) or 2 (ignored)");
  }

  // dE/dS_p = scale * keep * (keep * S - ref): 2 / (sum ref + 1e-7) for E_mask, 2 for the plain
  // sum of squares. The clamp of E_mask at 100 is applied to the vertex gradients later.
  static float gradient_scale(std::uint32_t object_pixels, MaskLossKind kind) {
    if (kind == MaskLossKind::SumOfSquares) return 2.0f;
    return 2.0f / (float(object_pixels) + 1e-7f);
  }

  // Entry gradients -> per (face, k) -> per vertex piece -> per camera-frame vertex; with
  // `clamp`, images whose E_mask is clamped at 100 get zero gradients.
  void record_vertex_gradients(RasterParams p, std::uint32_t n, std::uint32_t face_slots,
                               const Buffer& entry_grad, const Buffer& image_loss,
                               const Buffer& projected, const Buffer& view_buf,
                               const Buffer& grad_out, bool clamp) {
    const Buffer& face_grad = buffer("face_grad", std::size_t(face_slots) * 24, MemoryUse::Device);
    const Buffer& piece_grad =
        buffer("piece_grad", std::size_t(n) * n_pieces * 8, MemoryUse::Device);
    const Buffer& entry_offset = pool.at("entry_offset");
    dispatch_threads(face_gradients, {&entry_offset, &entry_grad, &face_grad}, &p, face_slots,
                     kThreads);
    p.mode = 0;
    dispatch_threads(vertex_gradients,
                     {&pieces, &incidence, &vertex_pieces, &face_grad, &piece_grad, &projected,
                      &view_buf, &grad_out, &image_loss},
                     &p, std::uint64_t(n) * n_pieces, kThreads);
    p.mode = clamp ? 2 : 1;
    dispatch_threads(vertex_gradients,
                     {&pieces, &incidence, &vertex_pieces, &face_grad, &piece_grad, &projected,
                      &view_buf, &grad_out, &image_loss},
                     &p, std::uint64_t(n) * nv, kThreads);
  }

  bool run_chunk(Job job, std::span<const View> views, const MaskTargets::Packed* targets,
                 std::span<const float> all_grad, MaskLossKind kind, bool want_silhouettes,
                 std::size_t first, MaskLossResult& out) {
    const std::uint32_t n = static_cast<std::uint32_t>(views.size());
    const std::uint32_t tiles = n * tiles_x * tiles_y;
    const std::uint32_t face_slots = n * nf * k_split;
    const std::size_t px = std::size_t(n) * pixels();
    RasterParams p = params(n);

    const Buffer& view_buf = buffer("views", std::size_t(n) * kViewFloats * 4, MemoryUse::Upload);
    for (std::uint32_t b = 0; b < n; ++b) {
      float* o = view_buf.as<float>() + b * kViewFloats;
      std::copy(views[b].T_camera_from_object.begin(), views[b].T_camera_from_object.end(), o);
      const Intrinsics& k = views[b].K;
      const float extra[8] = {k.fx, k.fy, k.cx, k.cy, views[b].scale, 0, 0, 0};
      std::copy(extra, extra + 8, o + 16);
    }
    const Buffer& projected = buffer("projected", std::size_t(n) * nv * 16, MemoryUse::Device);
    const Buffer& face_data = buffer("face_data", std::size_t(n) * nf * 32, MemoryUse::Device);
    const Buffer& face_rect = buffer("face_rect", std::size_t(n) * nf * 16, MemoryUse::Device);
    const Buffer& tile_offset =
        buffer("tile_offset", (std::size_t(tiles) + 1) * 4, MemoryUse::Device);
    const Buffer& entry_offset =
        buffer("entry_offset", (std::size_t(face_slots) + 1) * 4, MemoryUse::Device);
    const Buffer& results = buffer("results", 16, MemoryUse::Readback);

    stream.begin();
    stream.fill(tile_offset, 0, (std::size_t(tiles) + 1) * 4);
    dispatch_threads(project, {&vertices, &view_buf, &projected}, &p, std::uint64_t(n) * nv,
                     kThreads);
    dispatch_threads(face_setup, {&faces, &projected, &face_data, &face_rect}, &p,
                     std::uint64_t(n) * nf, kThreads);
    dispatch_threads(bin_count, {&face_data, &face_rect, &tile_offset, &entry_offset}, &p,
                     face_slots, kThreads);
    scan(entry_offset, face_slots, 0, results, "entry_scan");
    scan(tile_offset, tiles, 2, results, "tile_scan");
    stream.submit_and_wait();
    add_timings();
    const std::uint32_t* totals = results.as<std::uint32_t>();
    const std::size_t entries = totals[0];
    const std::size_t max_list = totals[3];
    // Entries live in storage buffers (32 bytes each) read as two rgba32f texels.
    if (entries * 32 > ctx.limits().max_storage_buffer_range ||
        entries * 2 > ctx.limits().max_texel_buffer_elements)
      return false;
    stats.list_entries += entries;
    stats.max_tile_list = std::max(stats.max_tile_list, max_list);

    const Buffer& tile_cursor = buffer("tile_cursor", std::size_t(tiles) * 4, MemoryUse::Device);
    const Buffer& tile_list = buffer("tile_list", entries * 32, MemoryUse::Device);
    const Buffer& tile_keys = buffer("tile_keys", entries * 8, MemoryUse::Device);
    const Buffer& transmit = buffer("transmit", px * 4, MemoryUse::Device);
    const std::uint32_t passes =
        std::max<std::uint32_t>(1, div_up(max_list, settings.max_list_pass));

    // Without a list long enough to need several passes, the mask loss's forward and backward
    // run fused in one pass over the tiles.
    const bool fused = job == Job::MaskLoss && passes == 1;
    stream.begin();
    stream.fill(tile_cursor, 0, std::size_t(tiles) * 4);
    const Buffer& labels = buffer("labels", std::size_t(tiles) * tile.lanes * 4, MemoryUse::Upload);
    // Written by the host with every tile's loss partials for S = 0, then by the raster passes for
    // the tiles they cover.
    const Buffer& tile_partials =
        buffer("tile_partials", std::size_t(tiles) * 8, MemoryUse::Upload);
    if (job == Job::MaskLoss) {
      const std::size_t first_tile = first * tiles_x * tiles_y;
      std::memcpy(labels.mapped(), targets->words.data() + first_tile * tile.lanes,
                  std::size_t(tiles) * tile.lanes * 4);
      const std::uint32_t* objects = targets->tile_objects.data() + first_tile;
      float* partials = tile_partials.as<float>();
      for (std::uint32_t i = 0; i < tiles; ++i)
        partials[2 * i] = partials[2 * i + 1] = float(objects[i]);
    }
    // The lists are put in order, and raster passes run, dispatched indirectly, over the tiles
    // with non-empty lists only.
    const Buffer& active = buffer("active_tiles", (std::size_t(tiles) + 1) * 4, MemoryUse::Device);
    const Buffer& args = buffer("dispatch_args", 16, MemoryUse::Device);
    const Buffer& long_tiles =
        buffer("long_tiles", (std::size_t(tiles) + 1) * 4, MemoryUse::Device);
    const Buffer& long_args = buffer("long_dispatch_args", 16, MemoryUse::Device);
    stream.fill(active, 0, 4);  // the counts; the lists are written up to them
    stream.fill(long_tiles, 0, 4);
    if (want_silhouettes) stream.fill(transmit, 0x3f800000u, px * 4);  // 1 - S = 1 where nothing is
    dispatch_threads(tile_classify(), {&tile_offset, &active, &long_tiles}, &p, tiles, kThreads);
    // A bitonic sort of lists up to `padded` long, its comparator pairs over x.
    std::uint32_t padded = 1;
    while (padded < max_list) padded *= 2;
    const std::uint32_t pair_groups = div_up(std::max<std::uint32_t>(padded / 2, 1), kThreads);
    stream.dispatch(dispatch_args, {&active, &args, &long_tiles, &long_args}, &pair_groups, 1);
    dispatch_threads(
        bin_fill, {&face_data, &face_rect, &tile_offset, &tile_cursor, &entry_offset, &tile_keys},
        &p, face_slots, kThreads);
    if (max_list > kRankedListLength)
      sort_long_lists(padded, tile_offset, long_tiles, tile_keys, long_args);
    stream.dispatch_indirect(bin_order, {&tile_keys, &tile_offset, &face_data, &tile_list, &active},
                             &p, args);
    const Buffer* loss_out = nullptr;
    const Buffer* grad_out = nullptr;
    const Buffer* status = nullptr;
    const Buffer* entry_grad = nullptr;
    if (job != Job::Forward) {
      loss_out = &buffer("image_loss", std::size_t(n) * 16, MemoryUse::Readback);
      entry_grad = &buffer("entry_grad", entries * 32, MemoryUse::Device);
      grad_out = &buffer("vertex_grad", std::size_t(n) * nv * 16, MemoryUse::Readback);
      status = &buffer("status", 16, MemoryUse::Readback);
      std::memset(status->mapped(), 0, 16);
      stream.fill(*entry_grad, 0, entries * 32);
    }
    if (fused) {
      const Buffer& scale = buffer("image_scale", std::size_t(n) * 4, MemoryUse::Upload);
      for (std::uint32_t b = 0; b < n; ++b)
        scale.as<float>()[b] = gradient_scale(targets->image_objects[first + b], kind);
      p.seg_begin = 0;
      p.seg_end = settings.max_list_pass;
      stream.dispatch_indirect(raster_fused(want_silhouettes),
                               {&tile_offset, &tile_list, &transmit, &labels, &tile_partials,
                                &scale, entry_grad, status, &active},
                               &p, args);
    } else {
      for (std::uint32_t s = 0; s < passes; ++s) {
        p.seg_begin = s * settings.max_list_pass;
        p.seg_end = p.seg_begin + settings.max_list_pass;
        stream.dispatch_indirect(
            raster_forward(s == 0, job == Job::MaskLoss),
            {&tile_offset, &tile_list, &transmit, &labels, &tile_partials, &active}, &p, args);
      }
    }
    const Buffer* silhouettes = nullptr;
    if (want_silhouettes) {
      silhouettes = &buffer("silhouettes", px * 4, MemoryUse::Readback);
      stream.copy(transmit, *silhouettes, px * 4);
    }
    if (job == Job::MaskLoss) {
      p.mode = kind == MaskLossKind::Normalized ? 0 : 1;
      dispatch_threads(loss_reduce, {&tile_partials, loss_out}, &p, n, 1);
    }
    if (job != Job::Forward && !fused) {
      const Buffer& grad_image =
          buffer("grad_image", job == Job::GradImage ? px * 4 : 4, MemoryUse::Upload);
      if (job == Job::GradImage)
        std::memcpy(grad_image.mapped(), all_grad.data() + first * pixels(), px * 4);
      for (std::uint32_t s = 0; s < passes; ++s) {
        p.seg_begin = s * settings.max_list_pass;
        p.seg_end = p.seg_begin + settings.max_list_pass;
        stream.dispatch_indirect(raster_backward(job == Job::GradImage),
                                 {&tile_offset, &tile_list, &transmit, &labels, loss_out,
                                  &grad_image, entry_grad, status, &active},
                                 &p, args);
      }
    }
    if (job != Job::Forward)
      record_vertex_gradients(p, n, face_slots, *entry_grad, *loss_out, projected, view_buf,
                              *grad_out, job == Job::MaskLoss);
    stream.submit_and_wait();
    add_timings();

    if (status && status->as<std::uint32_t>()[0] != 0)
      fail_device("the device ran the backward pass with a subgroup size other than the " +
                  std::to_string(ctx.limits().subgroup_size) + " it reports");
    if (silhouettes) {
      const float* t = silhouettes->as<float>();
      float* o = out.silhouettes.data() + first * pixels();
      for (std::size_t i = 0; i < px; ++i) o[i] = 1.0f - t[i];
    }
    if (job == Job::MaskLoss)
      for (std::uint32_t b = 0; b < n; ++b) out.loss[first + b] = loss_out->as<float>()[4 * b];
    if (grad_out) {
      const float* g = grad_out->as<float>();
      float* o = out.grad_vertices.data() + first * std::size_t(nv) * 3;
      for (std::size_t i = 0; i < std::size_t(n) * nv; ++i)
        for (int c = 0; c < 3; ++c) o[3 * i + c] = g[4 * i + c];
    }
    return true;
  }
};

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
  impl_->d_max = cutoff_distance(sigma_px);
}
const RenderStats& SilhouetteRenderer::stats() const { return impl_->stats; }

std::vector<float> SilhouetteRenderer::render(std::span<const View> views) {
  MaskLossResult out;
  impl_->run(Job::Forward, views, {}, {}, MaskLossKind::Normalized, true, out);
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
  impl_->run(Job::MaskLoss, views, &targets.packed(), {}, kind, keep_silhouettes, out);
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
  impl_->run(Job::GradImage, views, {}, grad_silhouettes, MaskLossKind::Normalized, false, out);
  return std::move(out.grad_vertices);
}

}  // namespace copvk
