#include "copvk/engine/geometry_energies.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "buffer.h"
#include "command_stream.h"
#include "compute_pipeline.h"
#include "copvk/engine/error.h"
#include "culling_bounds.h"
#include "dispatch_size.h"
#include "render_checks.h"

namespace copvk {
namespace {

// Mirrors shaders/geometry_params.glsl.
struct GeometryParams {
  std::uint32_t n_inits, n_frames, n_vertices, n_contacts, n_fingertips;
  float sg_scale, push_weight, pull_weight;
  std::uint32_t n_fingertip_contacts, n_clusters, frame;
  float pull_reach;
};
static_assert(sizeof(GeometryParams) == 48);

constexpr std::uint32_t kGroup = 64;        // local_size_x of the geometry shaders
constexpr std::uint32_t kPoseTexels = 4;    // POSE_TEXELS
constexpr std::uint32_t kPullTexels = 3;    // vec4 per pull_energy and pull_nearest invocation
constexpr std::uint32_t kClusterSize = 32;  // object vertices per cluster of E_pull's search
constexpr float kPhysicalWeight = 0.1f;     // the paper's E_push and E_pull weights
constexpr VkFormat kF4 = VK_FORMAT_R32G32B32A32_SFLOAT, kU1 = VK_FORMAT_R32_UINT;

void check_finite(std::span<const float> values, const std::string& what, std::size_t group) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      fail_input(what + " " + std::to_string(i / group) + " has a non-finite value");
}

// The smallest sorting network of the E_SG shader that takes T values.
std::uint32_t sort_size(std::uint32_t frames) {
  std::uint32_t n = 8;
  while (n < frames) n *= 2;
  return n;
}

Buffer upload_vec4(const Context& c, std::span<const float> xyz) {
  const std::size_t n = xyz.size() / 3;
  Buffer b(c, std::max<std::size_t>(n, 1) * 16, MemoryUse::Upload);
  float* out = b.as<float>();
  std::memset(out, 0, std::max<std::size_t>(n, 1) * 16);
  for (std::size_t i = 0; i < n; ++i) std::copy_n(xyz.data() + 3 * i, 3, out + 4 * i);
  return b;
}

template <typename T>
Buffer upload(const Context& c, const std::vector<T>& values) {
  Buffer b(c, std::max<std::size_t>(values.size() * sizeof(T), 16), MemoryUse::Upload);
  std::memcpy(b.mapped(), values.data(), values.size() * sizeof(T));
  return b;
}

// Each contact vertex's positions over the T frames, xyz after xyz, padded to whole texels
// (shaders/contact_consistency.comp's PACKED).
std::vector<float> packed_by_contact(const HandContacts& h) {
  const std::size_t C = h.contacts(), T = h.frames, stride = (3 * T + 3) / 4 * 4;
  std::vector<float> out(std::max<std::size_t>(C, 1) * stride, 0.0f);
  for (std::size_t c = 0; c < C; ++c)
    for (std::size_t t = 0; t < T; ++t)
      std::copy_n(h.positions.data() + 3 * (t * C + c), 3, out.data() + c * stride + 3 * t);
  return out;
}

}  // namespace

struct GeometryEnergies::Impl {
  const Context& ctx;
  std::uint32_t nv;
  Buffer vertices, normals;
  VertexClusters clusters;
  Buffer cluster_spheres, cluster_offsets, cluster_members;
  ComputePipeline pose, pull_nearest, pull;
  std::map<std::uint32_t, std::unique_ptr<ComputePipeline>> consistency;  // by T
  std::map<std::uint32_t, std::unique_ptr<ComputePipeline>> push;         // by C
  CommandStream stream;

  HandContacts hand;
  Buffer contacts, contact_normals, region_offsets;
  std::vector<Buffer> frame_contacts;  // per frame, E_push's uniform buffers
  Buffer packed_contacts;              // per contact vertex, its T positions: E_SG's
  std::map<std::string, Buffer> pool;

  Impl(const Context& c, std::span<const float> v, std::span<const float> n)
      : ctx(c),
        nv(static_cast<std::uint32_t>(v.size() / 3)),
        vertices(upload_vec4(c, v)),
        normals(upload_vec4(c, n)),
        clusters(cluster_vertices(v, kClusterSize)),
        cluster_spheres(upload(c, clusters.spheres)),
        cluster_offsets(upload(c, clusters.offsets)),
        cluster_members(upload(c, clusters.order)),
        pose(c, "pose_object", sizeof(GeometryParams), {}, {{0, kF4}, {1, kF4}, {2, kU1}}),
        pull_nearest(c, "pull_nearest", sizeof(GeometryParams), {},
                     {{0, kF4}, {1, kF4}, {2, kF4}, {3, kF4}, {4, kF4}, {5, kU1}, {6, kF4}}),
        pull(c, "pull_energy", sizeof(GeometryParams), {}, {{0, kF4}, {1, kF4}, {2, kU1}}),
        stream(c) {}

  const ComputePipeline& consistency_pipeline(std::uint32_t frames) {
    auto& slot = consistency[frames];
    if (!slot)
      slot = std::make_unique<ComputePipeline>(
          ctx, "contact_consistency_" + std::to_string(sort_size(frames)), sizeof(GeometryParams),
          std::vector<std::uint32_t>{frames}, TexelFormats{{0, kF4}, {1, kF4}, {2, kF4}});
    return *slot;
  }

  const ComputePipeline& push_pipeline(std::uint32_t contacts) {
    auto& slot = push[contacts];
    if (!slot)
      slot = std::make_unique<ComputePipeline>(ctx, "push_energy", sizeof(GeometryParams),
                                               std::vector<std::uint32_t>{contacts},
                                               TexelFormats{{0, kF4}, {1, kF4}, {3, kF4}});
    return *slot;
  }

  const Buffer& buffer(const std::string& name, std::size_t bytes, MemoryUse use) {
    Buffer& b = pool[name];
    if (b.size() < bytes || !b.handle()) b = Buffer(ctx, std::max<std::size_t>(bytes, 16), use);
    return b;
  }

  void set_hand(const HandContacts& h) {
    if (h.frames == 0) fail_input("hand contacts: no frames (T = 0)");
    if (h.frames > kMaxFrames)
      fail_input("hand contacts: " + std::to_string(h.frames) + " frames; at most " +
                 std::to_string(kMaxFrames) + " per segment");
    if (h.region_offsets.empty() || h.region_offsets.front() != 0)
      fail_input("hand contacts: region_offsets must start at 0");
    for (std::size_t r = 1; r < h.region_offsets.size(); ++r)
      if (h.region_offsets[r] < h.region_offsets[r - 1])
        fail_input("hand contacts: region_offsets must not decrease (region " +
                   std::to_string(r - 1) + ")");
    const std::uint32_t regions = static_cast<std::uint32_t>(h.region_offsets.size() - 1);
    if (h.fingertip_regions > regions)
      fail_input("hand contacts: " + std::to_string(h.fingertip_regions) +
                 " fingertip regions but only " + std::to_string(regions) + " regions");
    const std::size_t c = h.contacts();
    if (c * 16 > ctx.limits().max_uniform_buffer_range)
      fail_input("hand contacts: " + std::to_string(c) + " contact vertices; this device's " +
                 std::to_string(ctx.limits().max_uniform_buffer_range) +
                 "-byte uniform buffers hold at most " +
                 std::to_string(ctx.limits().max_uniform_buffer_range / 16) + " per frame");
    if (h.positions.size() != std::size_t(h.frames) * c * 3)
      fail_input("hand contacts: positions hold " + std::to_string(h.positions.size()) +
                 " values; expected T x C x 3 = " + std::to_string(std::size_t(h.frames) * c * 3));
    if (h.normals.size() != h.positions.size())
      fail_input("hand contacts: normals hold " + std::to_string(h.normals.size()) +
                 " values; expected as many as positions, " + std::to_string(h.positions.size()));
    if (h.frame_weights.size() != h.frames)
      fail_input("hand contacts: " + std::to_string(h.frame_weights.size()) +
                 " frame weights; expected one per frame, " + std::to_string(h.frames));
    check_finite(h.positions, "hand contacts: contact vertex (frame-major)", 3);
    check_finite(h.normals, "hand contacts: contact normal (frame-major)", 3);
    for (std::uint32_t t = 0; t < h.frames; ++t)
      if (!(std::isfinite(h.frame_weights[t]) && h.frame_weights[t] >= 0))
        fail_input("hand contacts: frame weight " + std::to_string(t) +
                   " must be a finite number >= 0");
    hand = h;
    contacts = upload_vec4(ctx, h.positions);
    contact_normals = upload_vec4(ctx, h.normals);
    region_offsets = Buffer(ctx, h.region_offsets.size() * 4, MemoryUse::Upload);
    std::memcpy(region_offsets.mapped(), h.region_offsets.data(), h.region_offsets.size() * 4);
    packed_contacts = upload(ctx, packed_by_contact(h));
    frame_contacts.clear();
    for (std::uint32_t t = 0; t < h.frames; ++t)
      frame_contacts.push_back(upload_vec4(
          ctx, std::span<const float>(h.positions).subspan(std::size_t(t) * c * 3, c * 3)));
    // Compiled here rather than in the first evaluation.
    consistency_pipeline(h.frames);
    if (c > 0) push_pipeline(static_cast<std::uint32_t>(c));
  }

  GeometryResult evaluate(std::span<const std::array<float, 16>> poses,
                          std::span<const float> scales, const GeometryTerms& terms) {
    if (hand.frames == 0) fail_input("geometry energies: set_hand() before evaluate()");
    const std::uint32_t T = hand.frames;
    if (scales.empty()) fail_input("geometry energies: no initialisations (K = 0)");
    const std::size_t K = scales.size();
    if (poses.size() != K * T)
      fail_input("geometry energies: " + std::to_string(poses.size()) +
                 " poses; expected K x T = " + std::to_string(K * T));
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (float x : poses[i])
        if (!std::isfinite(x))
          fail_input("geometry energies: pose " + std::to_string(i) + " (init " +
                     std::to_string(i / T) + ", frame " + std::to_string(i % T) +
                     ") is not finite");
    for (std::size_t k = 0; k < K; ++k)
      if (!(std::isfinite(scales[k]) && scales[k] > 0))
        fail_input("geometry energies: scale of init " + std::to_string(k) +
                   " must be a positive finite number");
    for (float w : {terms.stable_grasp_weight, terms.physical_weight})
      if (!(std::isfinite(w) && w >= 0))
        fail_input("geometry energies: term weights must be finite numbers >= 0");
    if (!(terms.pull_reach > 0))
      fail_input("geometry energies: E_pull's reach must be > 0 (infinity: no limit)");

    GeometryResult out;
    out.stable_grasp.assign(K, 0.0);
    out.push.assign(K, 0.0);
    out.pull.assign(K, 0.0);
    out.grad_vertices.assign(K * T * nv * 3, 0.0f);
    // Inits are independent: as many per submission as the largest buffer allows.
    const std::size_t per_init = std::size_t(T) * nv * 16;
    const std::size_t limit = std::min<std::uint64_t>(ctx.limits().max_storage_buffer_range,
                                                      ctx.limits().max_texel_buffer_elements * 16);
    if (per_init > limit)
      fail_input("geometry energies: T x V = " + std::to_string(std::size_t(T) * nv) +
                 " posed vertices per init exceed this device's " + mib(limit) + " buffers");
    const std::size_t chunk = std::max<std::size_t>(1, limit / per_init);
    for (std::size_t first = 0; first < K; first += chunk)
      run_chunk(poses, scales, terms, first, std::min(chunk, K - first), out);
    return out;
  }

  void run_chunk(std::span<const std::array<float, 16>> poses, std::span<const float> scales,
                 const GeometryTerms& terms, std::size_t first, std::size_t n,
                 GeometryResult& out) {
    const std::uint32_t T = hand.frames, C = hand.contacts(), R = hand.fingertip_regions;
    const std::uint32_t k_n = static_cast<std::uint32_t>(n);
    const std::size_t kt_n = n * T;
    GeometryParams p{k_n,
                     T,
                     nv,
                     C,
                     R,
                     C > 0 ? terms.stable_grasp_weight / (float(T) * float(C) * float(nv)) : 0.0f,
                     kPhysicalWeight * terms.physical_weight,
                     kPhysicalWeight * terms.physical_weight,
                     hand.region_offsets[R],
                     static_cast<std::uint32_t>(clusters.offsets.size() - 1),
                     0,
                     terms.pull_reach};

    const Buffer& pose_buf = buffer("poses", kt_n * kPoseTexels * 16, MemoryUse::Upload);
    float* pb = pose_buf.as<float>();
    for (std::size_t i = 0; i < kt_n; ++i) {
      const std::size_t kt = first * T + i;
      std::copy_n(poses[kt].data(), 12, pb + 16 * i);
      const float extra[4] = {scales[first + i / T], hand.frame_weights[i % T], 0, 0};
      std::copy_n(extra, 4, pb + 16 * i + 12);
    }
    const std::size_t vertices_bytes = kt_n * nv * 16;
    const Buffer& posed = buffer("posed", vertices_bytes, MemoryUse::Device);
    const Buffer& posed_clustered = buffer("posed_clustered", vertices_bytes, MemoryUse::Device);
    const std::uint32_t groups_x = div_up(nv, kGroup);
    const std::size_t max_subgroups = kGroup;  // per workgroup, for any subgroup size
    const std::uint32_t push_groups_x = div_up(nv, 2 * kGroup);  // E_push: two vertices each
    const std::size_t sg_partials_n = n * groups_x * max_subgroups;
    const std::size_t push_partials_n = kt_n * push_groups_x * max_subgroups;
    const Buffer* sg_grad = nullptr;
    const Buffer* sg_partials = nullptr;
    const Buffer* push_grad = nullptr;
    const Buffer* push_partials = nullptr;
    const Buffer* pull_out = nullptr;

    stream.begin();
    stream.dispatch(pose, {&vertices, &pose_buf, &cluster_members, &posed, &posed_clustered}, &p,
                    groups_x, static_cast<std::uint32_t>(kt_n));
    if (terms.stable_grasp) {
      sg_grad = &buffer("sg_grad", vertices_bytes, MemoryUse::Readback);
      sg_partials = &buffer("sg_partials", sg_partials_n * 4, MemoryUse::Readback);
      stream.fill(*sg_partials, 0, sg_partials_n * 4);
      stream.dispatch(consistency_pipeline(T),
                      {&posed, &pose_buf, &packed_contacts, sg_grad, sg_partials}, &p, groups_x,
                      k_n);
    }
    if (terms.push) {
      push_grad = &buffer("push_grad", vertices_bytes, MemoryUse::Readback);
      push_partials = &buffer("push_partials", push_partials_n * 4, MemoryUse::Readback);
      stream.fill(*push_partials, 0, push_partials_n * 4);
      if (C == 0) stream.fill(*push_grad, 0, vertices_bytes);  // no neighbours: E_push = 0
      for (std::uint32_t t = 0; C > 0 && t < T; ++t) {
        GeometryParams frame = p;
        frame.frame = t;
        stream.dispatch(
            push_pipeline(C),
            {&posed, &pose_buf, &frame_contacts[t], &contact_normals, push_grad, push_partials},
            &frame, push_groups_x, k_n);
      }
    }
    if (terms.pull && R > 0) {
      const std::uint32_t F = p.n_fingertip_contacts;
      const Buffer& nearest =
          buffer("pull_nearest", kt_n * F * kPullTexels * 16, MemoryUse::Device);
      pull_out = &buffer("pull_out", kt_n * R * kPullTexels * 16, MemoryUse::Readback);
      if (F > 0)
        stream.dispatch(pull_nearest,
                        {&posed, &pose_buf, &contacts, &normals, &cluster_spheres, &cluster_offsets,
                         &posed_clustered, &nearest},
                        &p, div_up(F, kGroup), static_cast<std::uint32_t>(kt_n));
      stream.dispatch(pull, {&nearest, &pose_buf, &region_offsets, pull_out}, &p,
                      div_up(kt_n * R, kGroup));
    }
    stream.submit_and_wait();

    float* grad = out.grad_vertices.data() + first * T * nv * 3;
    for (const Buffer* g : {sg_grad, push_grad}) {
      if (!g) continue;
      const float* src = g->as<float>();
      for (std::size_t i = 0; i < kt_n * nv; ++i)
        for (int c = 0; c < 3; ++c) grad[3 * i + c] += src[4 * i + c];
    }
    if (sg_partials) {
      const float* s = sg_partials->as<float>();
      const std::size_t per_init = groups_x * max_subgroups;
      for (std::size_t i = 0; i < sg_partials_n; ++i)
        out.stable_grasp[first + i / per_init] += s[i];
    }
    if (push_partials) {
      const float* s = push_partials->as<float>();
      const std::size_t per_init = std::size_t(T) * push_groups_x * max_subgroups;
      for (std::size_t i = 0; i < push_partials_n; ++i) out.push[first + i / per_init] += s[i];
    }
    if (pull_out) {
      const float* s = pull_out->as<float>();
      for (std::size_t i = 0; i < kt_n * R; ++i) {
        const float* e = s + 12 * i;
        const std::size_t kt = i / R;
        out.pull[first + kt / T] += e[0];
        if (e[2] == 0.0f) continue;  // empty region
        std::uint32_t v;
        std::memcpy(&v, &e[1], 4);
        if (v >= nv)
          fail_device("geometry energies: E_pull's search returned object vertex " +
                      std::to_string(v) + " of " + std::to_string(nv));
        for (int c = 0; c < 3; ++c) grad[(kt * nv + v) * 3 + c] += e[4 + c];
        out.grad_normals.push_back(
            {static_cast<std::uint32_t>(first * T + kt), v, {e[8], e[9], e[10]}});
      }
    }
  }
};

GeometryEnergies::GeometryEnergies(const Context& context, std::span<const float> object_vertices,
                                   std::span<const float> object_normals) {
  if (object_vertices.empty() || object_vertices.size() % 3 != 0)
    fail_input("geometry energies: object vertices must be a non-empty list of xyz triples");
  if (object_normals.size() != object_vertices.size())
    fail_input("geometry energies: " + std::to_string(object_normals.size() / 3) +
               " object normals for " + std::to_string(object_vertices.size() / 3) +
               " vertices; expected one per vertex");
  check_finite(object_vertices, "geometry energies: object vertex", 3);
  check_finite(object_normals, "geometry energies: object normal", 3);
  impl_ = std::make_unique<Impl>(context, object_vertices, object_normals);
}

GeometryEnergies::~GeometryEnergies() = default;

std::uint32_t GeometryEnergies::vertex_count() const { return impl_->nv; }

void GeometryEnergies::set_hand(const HandContacts& hand) { impl_->set_hand(hand); }

GeometryResult GeometryEnergies::evaluate(std::span<const std::array<float, 16>> poses,
                                          std::span<const float> scales,
                                          const GeometryTerms& terms) {
  return impl_->evaluate(poses, scales, terms);
}

}  // namespace copvk
