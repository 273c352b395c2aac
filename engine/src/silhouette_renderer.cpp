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

// One chunk of a call: its views and what is asked of them, and what binning found.
struct Chunk {
  Job job = Job::Forward;
  std::span<const View> views;
  const MaskTargets::Packed* targets = nullptr;
  std::span<const float> grad_image;  // the whole call's
  MaskLossKind kind = MaskLossKind::Normalized;
  bool want_silhouettes = false;
  std::size_t first = 0;  // the chunk's first view in the call
  std::uint32_t n = 0, tiles = 0, face_slots = 0;
  std::size_t px = 0;
  RasterParams p{};
  std::size_t entries = 0, max_list = 0;
  std::uint32_t passes = 1;
  bool fused = false;  // the mask loss's forward and backward in one pass
};

}  // namespace

struct SilhouetteRenderer::Impl {
  // A buffer one stage writes per chunk, grown to what a chunk needs and kept for the next.
  struct Scratch {
    MemoryUse use;
    Buffer buffer;
    explicit Scratch(MemoryUse u) : use(u) {}
  };

  // Each stage's buffers. Binning: the views, the projected vertices, each face's setup and tile
  // rectangle, the per-tile and per-(face, k) pair counts scanned into offsets, and the totals the
  // host reads back (pairs, longest list).
  struct ScanScratch {
    Scratch sums{MemoryUse::Device}, maxima{MemoryUse::Device};
  };
  struct BinScratch {
    Scratch views{MemoryUse::Upload}, projected{MemoryUse::Device}, face_data{MemoryUse::Device},
        face_rect{MemoryUse::Device}, tile_offset{MemoryUse::Device},
        entry_offset{MemoryUse::Device}, totals{MemoryUse::Readback};
    ScanScratch entry_scan, tile_scan;
  };
  // Ordering: every tile's list of (face, k) entries filled, sorted by face, and the tiles with a
  // non-empty (and a long) list for the indirect dispatches.
  struct OrderScratch {
    Scratch tile_cursor{MemoryUse::Device}, tile_list{MemoryUse::Device},
        tile_keys{MemoryUse::Device}, active_tiles{MemoryUse::Device},
        dispatch_args{MemoryUse::Device}, long_tiles{MemoryUse::Device},
        long_dispatch_args{MemoryUse::Device};
  };
  // Raster: 1 - S per pixel, the packed labels and per-tile loss partials, the per-image gradient
  // scale of the fused pass, the silhouettes read back, and dL/dS given by the caller.
  struct RasterScratch {
    Scratch transmit{MemoryUse::Device}, labels{MemoryUse::Upload},
        tile_partials{MemoryUse::Upload}, image_scale{MemoryUse::Upload},
        silhouettes{MemoryUse::Readback}, grad_image{MemoryUse::Upload};
  };
  // Gradients: the losses, per-entry, per-(face, k) and per-piece gradients, the vertex gradients
  // read back, and the backward pass's subgroup check.
  struct GradientScratch {
    Scratch image_loss{MemoryUse::Readback}, entry_grad{MemoryUse::Device},
        face_grad{MemoryUse::Device}, piece_grad{MemoryUse::Device},
        vertex_grad{MemoryUse::Readback}, status{MemoryUse::Readback};
  };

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
      scan_blocks, scan_apply, loss_reduce, face_gradients, vertex_gradients, dispatch_args,
      tile_classify;
  // The raster shaders specialised by their variant flags (constants 13, 14, ...), each made on
  // first use and kept.
  using Variants = std::map<std::vector<std::uint32_t>, std::unique_ptr<ComputePipeline>>;
  Variants forward_variants, fused_variants, backward_variants;
  CommandStream stream;

  BinScratch bin_scratch;
  OrderScratch order_scratch;
  RasterScratch raster_scratch;
  GradientScratch gradient_scratch;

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

  Buffer upload(const void* data, std::size_t bytes) const {
    Buffer b(ctx, bytes, MemoryUse::Upload);
    std::memcpy(b.mapped(), data, bytes);
    return b;
  }

  const ComputePipeline& variant(Variants& made, const char* shader,
                                 const std::vector<std::uint32_t>& flags,
                                 const TexelFormats& texels) {
    auto& slot = made[flags];
    if (!slot) {
      auto constants = spec;
      constants.insert(constants.end(), flags.begin(), flags.end());
      slot =
          std::make_unique<ComputePipeline>(ctx, shader, sizeof(RasterParams), constants, texels);
    }
    return *slot;
  }
  const ComputePipeline& raster_forward(bool first_pass, bool with_loss) {
    return variant(forward_variants, "raster_forward", {first_pass, with_loss},
                   {{0, kU1}, {1, kF4}, {3, kU1}, {5, kU1}});
  }
  const ComputePipeline& raster_fused(bool store_silhouette) {
    return variant(fused_variants, "raster_fused", {store_silhouette},
                   {{0, kU1}, {1, kF4}, {3, kU1}, {5, kF1}, {8, kU1}});
  }
  const ComputePipeline& raster_backward(bool grad_from_image) {
    return variant(backward_variants, "raster_backward", {grad_from_image},
                   {{0, kU1}, {1, kF4}, {2, kF1}, {3, kU1}, {4, kF4}, {5, kF1}, {8, kU1}});
  }

  const Buffer& grown(Scratch& s, std::size_t bytes) {
    if (s.buffer.size() < bytes || !s.buffer.handle())
      s.buffer = Buffer(ctx, std::max<std::size_t>(bytes, 4), s.use);
    return s.buffer;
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
            ScanScratch& scratch) {
    ScanParams sp{n, div_up(n, kScanBlock), result_index};
    const Buffer& sums = grown(scratch.sums, std::size_t(sp.n_blocks) * 4);
    const Buffer& maxima = grown(scratch.maxima, std::size_t(sp.n_blocks) * 4);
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

  // Projects the chunk's vertices, sets up its faces, counts the (face, tile) pairs and scans
  // the counts into offsets; then reads back how many pairs there are and the longest list.
  // False where the pairs would not fit the device's buffers.
  bool bin(Chunk& c) {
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

  // Records filling every tile's list, sorting the long ones by face and putting them in
  // order, and the indirect dispatch sizes over the tiles with a non-empty list.
  void order(const Chunk& c) {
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
    dispatch_threads(
        bin_fill, {&face_data, &face_rect, &tile_offset, &tile_cursor, &entry_offset, &tile_keys},
        &c.p, c.face_slots, kThreads);
    if (c.max_list > kRankedListLength)
      sort_long_lists(padded, tile_offset, long_tiles, tile_keys, long_args);
    stream.dispatch_indirect(bin_order, {&tile_keys, &tile_offset, &face_data, &tile_list, &active},
                             &c.p, args);
  }

  // The gradient buffers of a job that has gradients, sized for the chunk and cleared.
  void prepare_gradients(const Chunk& c) {
    GradientScratch& g = gradient_scratch;
    grown(g.image_loss, std::size_t(c.n) * 16);
    stream.fill(grown(g.entry_grad, c.entries * 32), 0, c.entries * 32);
    grown(g.vertex_grad, std::size_t(c.n) * nv * 16);
    std::memset(grown(g.status, 16).mapped(), 0, 16);
  }

  // Records the raster passes over the ordered lists: forward (with the loss's partials), or
  // the mask loss fused with its backward where one pass covers every list, then the loss's
  // reduction and, for the other jobs with gradients, the backward passes.
  void raster(const Chunk& c) {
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
                               {&tile_offset, &tile_list, &transmit, &labels, &tile_partials,
                                &scale, entry_grad, status, &active},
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

  // Records entry gradients -> per (face, k) -> per vertex piece -> per camera-frame vertex;
  // for the mask loss, images whose E_mask is clamped at 100 get zero gradients.
  void vertex_gradients_of(const Chunk& c) {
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

  // Copies what the chunk computed into the call's result.
  void read_back(const Chunk& c, MaskLossResult& out) {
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

  // One chunk through the stages; false where its pairs do not fit the device's buffers.
  bool run_chunk(Chunk c, MaskLossResult& out) {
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
