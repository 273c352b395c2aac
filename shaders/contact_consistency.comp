#version 460
#extension GL_GOOGLE_include_directive : require
// E_SG (docs/method.md) and its gradient for one (init k, object vertex v) per invocation, over
// every contact vertex c: with x_t = |o_t - h_t,c|^2 over the T frames and w_t = lambda_f(t),
//   F = sum_{i,j} w_i |x_i - x_j|,  dF/dx_i = sum_j (w_i + w_j) sgn(x_i - x_j),
// both from the sorted x_t, O(T log T) instead of O(T^2): with n_b, W_b (n_a, W_a) the count
// and weight of values strictly below (above) x_i, dF/dx_i = w_i (n_b - n_a) + W_b - W_a, and
// F = sum_i x_i dF/dx_i since F is homogeneous of degree 1. Without ties, slot s of the sorted
// values has n_b = s and W_b = the prefix sum of the weights, one pass; ties (sgn 0, as PyTorch's
// abs has) need the bounds of each tie group, a second pass taken only where a lane has one.
// The sort is a sorting network in registers (constant indices only: lavapipe turns a per-lane
// array index into memory traffic); its recorded swaps, replayed backwards, take the gradient
// back to frame order. SORT_N >= T comes from the variant (sorting_network_N.glsl); slots from T
// on would be padding, which sorts last and stays there.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "geometry_params.glsl"
#if SORT_N_VARIANT == 8
#include "sorting_network_8.glsl"
#elif SORT_N_VARIANT == 16
#include "sorting_network_16.glsl"
#elif SORT_N_VARIANT == 32
#include "sorting_network_32.glsl"
#elif SORT_N_VARIANT == 64
#include "sorting_network_64.glsl"
#else
#include "sorting_network_128.glsl"
#endif
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer posed_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform samplerBuffer contact_texels;  // per contact vertex: PACKED texels
layout(std430, binding = 3) writeonly buffer Grad { vec4 grad_out[]; };
layout(std430, binding = 4) writeonly buffer Partials { float partials[]; };

const float PADDING = 3.0e38;

// T, a specialization constant: slots from T on and the comparators that reach them (no-ops,
// since padding stays last) compile away.
layout(constant_id = 0) const uint T = SORT_N;
// A contact vertex's T positions, packed 4 floats to a texel: each texel fetch costs lavapipe a
// load per lane, so 3T/4 of them rather than T.
const uint PACKED = (3u * T + 3u) / 4u;
#define PACKED_MAX ((3u * SORT_N + 3u) / 4u)
#define PACKED_FLOAT(f) packed[(f) / 4u][(f) % 4u]
float lambda[SORT_N];
float total_weight;

// F for one (contact, object vertex) pair over the T frames, with dF/do_t added to grad.
float pair_energy(vec3 h[SORT_N], vec3 o[SORT_N], inout vec3 grad[SORT_N]) {
  float x[SORT_N], w[SORT_N], g[SORT_N];
  vec3 diff[SORT_N];
  bool swapped[SORT_COMPARATORS];
#define LOAD_PAIR(s)                                \
  {                                                 \
    diff[s] = o[s] - h[s];                          \
    x[s] = s < T ? dot(diff[s], diff[s]) : PADDING; \
    w[s] = lambda[s];                               \
  }
  FOR_EACH_SORT_SLOT(LOAD_PAIR)
// Selects rather than min and max: lavapipe gives GLSL's min and max NaN semantics at two
// extra instructions each, and x holds no NaN (E_SG 76 -> 71 ms at T = 30).
#define CE(a, b, n)                 \
  if (b < T) {                      \
    bool swap = x[a] > x[b];        \
    swapped[n] = swap;              \
    float lo = swap ? x[b] : x[a];  \
    x[b] = swap ? x[a] : x[b];      \
    x[a] = lo;                      \
    float wa = swap ? w[b] : w[a];  \
    w[b] = swap ? w[a] : w[b];      \
    w[a] = wa;                      \
  }
  SORTING_NETWORK
#undef CE
  float weight_below = 0.0;
  bool tied = false;
#define WITHOUT_TIES(s)                                                                   \
  if (s < T) {                                                                            \
    g[s] = w[s] * float(2 * int(s) - int(T) + 2) + 2.0 * weight_below - total_weight;     \
    weight_below += w[s];                                                                 \
    tied = tied || (s + 1u < T && x[s] == x[min(s + 1u, SORT_N - 1u)]);                   \
  } else {                                                                                \
    g[s] = 0.0;                                                                           \
  }
  FOR_EACH_SORT_SLOT(WITHOUT_TIES)
  if (tied) {
    // Counts and weights strictly below / above each slot's tie group.
    float count_below[SORT_N], weight_strictly_below[SORT_N];
    float tie_count = 0.0, tie_weight = 0.0;
    weight_below = 0.0;
#define UPWARDS(s)                                         \
  if (s < T) {                                             \
    bool same = s > 0u && x[s] == x[s > 0u ? s - 1u : 0u]; \
    tie_count = same ? tie_count : float(s);               \
    tie_weight = same ? tie_weight : weight_below;         \
    count_below[s] = tie_count;                            \
    weight_strictly_below[s] = tie_weight;                 \
    weight_below += w[s];                                  \
  }
    FOR_EACH_SORT_SLOT(UPWARDS)
    float weight_above = 0.0;
    tie_count = 0.0;
    tie_weight = 0.0;
#define DOWNWARDS(s)                                                                    \
  if (s < T) {                                                                          \
    bool same = s + 1u < T && x[s] == x[min(s + 1u, SORT_N - 1u)];                      \
    tie_count = same ? tie_count : float(T - 1u - s);                                   \
    tie_weight = same ? tie_weight : weight_above;                                      \
    g[s] = w[s] * (count_below[s] - tie_count) + weight_strictly_below[s] - tie_weight; \
    weight_above += w[s];                                                               \
  }
    FOR_EACH_SORT_SLOT_REVERSED(DOWNWARDS)
  }
  // Offsets from the smallest value keep the float sum small; sum_s g[s] = 0.
  float base = x[0], energy = 0.0;
#define ENERGY(s) \
  if (s < T) energy += (x[s] - base) * g[s];
  FOR_EACH_SORT_SLOT(ENERGY)
#define CE(a, b, n)   \
  if (b < T && swapped[n]) {   \
    float ga = g[a];  \
    g[a] = g[b];      \
    g[b] = ga;        \
  }
  SORTING_NETWORK_REVERSED
#undef CE
#define ACCUMULATE(s) grad[s] += g[s] * diff[s];
  FOR_EACH_SORT_SLOT(ACCUMULATE)
  return energy;
}

// One object vertex per invocation: with two, sharing each contact vertex's fetches, the spilled
// sort state outgrew a 32 KiB L1 cache on lavapipe (73 against 51.5 ms, docs/experiments.md).
void main() {
  uint k = gl_GlobalInvocationID.y, V = gp.n_vertices, C = gp.n_contacts;
  uint v = gl_GlobalInvocationID.x;
  // Lanes past the last vertex return: a subgroup with none left then skips the contact loop
  // (V = 712 leaves 7 of 96 subgroups per init idle).
  if (v >= V) return;
  vec3 o[SORT_N], grad[SORT_N];
  total_weight = 0.0;
#define LOAD_FRAME(s)                                                                 \
  {                                                                                   \
    uint kt = k * T + min(s, T - 1u);                                                 \
    o[s] = texelFetch(posed_texels, int(kt * V + v)).xyz;                             \
    lambda[s] = s < T ? texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y : 0.0;  \
    total_weight += lambda[s];                                                        \
    grad[s] = vec3(0.0);                                                              \
  }
  FOR_EACH_SORT_SLOT(LOAD_FRAME)
  float energy = 0.0;
  for (uint c = 0u; c < C; ++c) {
    vec3 h[SORT_N];
    vec4 packed[PACKED_MAX];
#define FETCH_PACKED(s) \
  if (s < PACKED) packed[min(s, PACKED_MAX - 1u)] = texelFetch(contact_texels, int(c * PACKED + s));
    FOR_EACH_SORT_SLOT(FETCH_PACKED)
#define LOAD_CONTACT(s)                                                     \
  {                                                                         \
    uint f = 3u * min(s, T - 1u);                                           \
    h[s] = vec3(PACKED_FLOAT(f), PACKED_FLOAT(f + 1u), PACKED_FLOAT(f + 2u)); \
  }
    FOR_EACH_SORT_SLOT(LOAD_CONTACT)
    energy += pair_energy(h, o, grad);
  }
#define STORE(s) \
  if (s < T) grad_out[(k * T + s) * V + v] = vec4((2.0 * gp.sg_scale) * grad[s], 0.0);
  FOR_EACH_SORT_SLOT(STORE)
  float total = subgroupAdd(gp.sg_scale * energy);
  uint index = (k * gl_NumWorkGroups.x + gl_WorkGroupID.x) * MAX_SUBGROUPS + gl_SubgroupID;
  if (subgroupElect()) partials[index] = total;
}
