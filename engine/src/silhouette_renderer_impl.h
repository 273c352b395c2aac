#pragma once
// The silhouette renderer's internals, shared by silhouette_renderer.cpp (set-up, the public
// calls, chunking) and silhouette_stages.cpp (the stages of one chunk: bin, order, raster,
// gradients).
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "buffer.h"
#include "command_stream.h"
#include "compute_pipeline.h"
#include "copvk/engine/silhouette_renderer.h"
#include "mesh_topology.h"
#include "tile_layout.h"

namespace copvk {

struct SilhouetteRenderer::Impl {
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
  static constexpr std::uint32_t kScanBlock = 2048;
  static constexpr std::uint32_t kThreads = 256;
  // Tiles one binning invocation may visit.
  static constexpr std::uint32_t kMaxTileRowsWork = 16384;
  static constexpr std::uint32_t kMaxIncidencePiece = 2048;
  static constexpr std::uint32_t kViewFloats = 24;
  static constexpr std::uint32_t kRankedListLength = 1024;  // mirrors shaders/list_order.glsl
  // Faces whose probability at a pixel outside them is below this are skipped there
  // (docs/method.md, "Soft silhouette").
  static constexpr float kCutoffProbability = 1e-4f;

  enum class Job { Forward, MaskLoss, GradImage };

  // Texel formats of the read-only bindings (the shaders read them as samplerBuffer or
  // usamplerBuffer).
  static constexpr VkFormat kF1 = VK_FORMAT_R32_SFLOAT, kF2 = VK_FORMAT_R32G32_SFLOAT,
                            kF4 = VK_FORMAT_R32G32B32A32_SFLOAT, kU1 = VK_FORMAT_R32_UINT,
                            kU2 = VK_FORMAT_R32G32_UINT, kU4 = VK_FORMAT_R32G32B32A32_UINT;

  // The squared distance beyond which a face's probability falls under kCutoffProbability.
  static float cutoff_distance(float sigma_px);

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
       const RenderSettings& s);

  Buffer upload(const void* data, std::size_t bytes) const;

  const ComputePipeline& variant(Variants& made, const char* shader,
                                 const std::vector<std::uint32_t>& flags,
                                 const TexelFormats& texels);
  const ComputePipeline& raster_forward(bool first_pass, bool with_loss);
  const ComputePipeline& raster_fused(bool store_silhouette);
  const ComputePipeline& raster_backward(bool grad_from_image);

  const Buffer& grown(Scratch& s, std::size_t bytes);

  std::uint32_t pixels() const { return settings.width * settings.height; }

  // Largest per-image footprint of any chunk buffer, which bounds the images per chunk.
  std::size_t per_image_bytes() const;

  // Most texels any per-image slice of a chunk buffer read through a texel view holds (the list
  // entries are checked once counted).
  std::size_t per_image_texels() const;

  RasterParams params(std::uint32_t n_images) const;

  void dispatch_threads(const ComputePipeline& pipe, std::initializer_list<const Buffer*> bufs,
                        const void* push, std::uint64_t threads, std::uint32_t per_group);

  void scan(const Buffer& data, std::uint32_t n, std::uint32_t result_index, const Buffer& results,
            ScanScratch& scratch);

  // Sorts the keys of every list longer than kRankedListLength by face: bitonic merges of
  // blocks of 2, 4, ..., `padded` keys, each a first step that pairs a block's ends and then
  // steps at halving distances, every step one dispatch over all long lists.
  void sort_long_lists(std::uint32_t padded, const Buffer& tile_offset, const Buffer& long_tiles,
                       const Buffer& tile_keys, const Buffer& long_args);

  void add_timings();

  void run(Job job, std::span<const View> views, const MaskTargets::Packed* targets,
           std::span<const float> grad_image, MaskLossKind kind, bool want_silhouettes,
           MaskLossResult& out);

  MaskTargets prepare_targets(std::span<const std::uint8_t> labels) const;

  // Labels are checked while they are packed, which saves a pass over them; this finds the
  // first bad one for the message.
  [[noreturn]] static void fail_bad_label(std::span<const std::uint8_t> labels);

  // dE/dS_p = scale * keep * (keep * S - ref): 2 / (sum ref + 1e-7) for E_mask, 2 for the plain
  // sum of squares. The clamp of E_mask at 100 is applied to the vertex gradients later.
  static float gradient_scale(std::uint32_t object_pixels, MaskLossKind kind);

  // Projects the chunk's vertices, sets up its faces, counts the (face, tile) pairs and scans
  // the counts into offsets; then reads back how many pairs there are and the longest list.
  // False where the pairs would not fit the device's buffers.
  bool bin(Chunk& c);

  // Records filling every tile's list, sorting the long ones by face and putting them in
  // order, and the indirect dispatch sizes over the tiles with a non-empty list.
  void order(const Chunk& c);

  // The gradient buffers of a job that has gradients, sized for the chunk and cleared.
  void prepare_gradients(const Chunk& c);

  // Records the raster passes over the ordered lists: forward (with the loss's partials), or
  // the mask loss fused with its backward where one pass covers every list, then the loss's
  // reduction and, for the other jobs with gradients, the backward passes.
  void raster(const Chunk& c);

  // Records entry gradients -> per (face, k) -> per vertex piece -> per camera-frame vertex;
  // for the mask loss, images whose E_mask is clamped at 100 get zero gradients.
  void vertex_gradients_of(const Chunk& c);

  // Copies what the chunk computed into the call's result.
  void read_back(const Chunk& c, MaskLossResult& out);

  // One chunk through the stages; false where its pairs do not fit the device's buffers.
  bool run_chunk(Chunk c, MaskLossResult& out);
};

}  // namespace copvk
