#version 460
#extension GL_GOOGLE_include_directive : require
// E_SG (SPEC.md) and its gradient for one (init k, object vertex v) per invocation, over every
// contact vertex c: with x_t = |o_t - h_t,c|^2 over the T frames and w_t = lambda_f(t),
//   F = sum_{i,j} w_i |x_i - x_j|,  dF/dx_i = sum_j (w_i + w_j) sgn(x_i - x_j),
// both from the sorted x_t with prefix sums, O(T log T) instead of O(T^2): with n_b, W_b (n_a,
// W_a) the count and weight of values strictly below (above) x_i, dF/dx_i = w_i (n_b - n_a) +
// W_b - W_a, and sum_j |x_i - x_j| from prefix sums of the sorted values. Ties have sgn 0, as
// PyTorch's abs has. The sort is a sorting network in registers (constant indices only:
// lavapipe turns a per-lane array index into memory traffic); SORT_N >= T comes from the
// variant (sorting_network_N.glsl), slots from T on are padding that sorts last.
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
layout(binding = 2) uniform samplerBuffer contact_texels;
layout(std430, binding = 3) writeonly buffer Grad { vec4 grad_out[]; };
layout(std430, binding = 4) writeonly buffer Partials { float partials[]; };

const float PADDING = 3.0e38;

void main() {
  uint v = gl_GlobalInvocationID.x, k = gl_GlobalInvocationID.y;
  bool live = v < gp.n_vertices;
  uint vv = min(v, gp.n_vertices - 1u);
  uint T = gp.n_frames, C = gp.n_contacts;
  vec3 o[SORT_N], grad[SORT_N];
  float lambda[SORT_N];
#define LOAD_FRAME(s)                                                                    \
  {                                                                                      \
    uint kt = k * T + min(s, T - 1u);                                                    \
    o[s] = texelFetch(posed_texels, int(kt * gp.n_vertices + vv)).xyz;                   \
    lambda[s] = s < T ? texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y : 0.0;     \
    grad[s] = vec3(0.0);                                                                 \
  }
  FOR_EACH_SORT_SLOT(LOAD_FRAME)
  float energy = 0.0;
  for (uint c = 0u; c < C; ++c) {
    float x[SORT_N], w[SORT_N], slot[SORT_N], g[SORT_N];
    vec3 diff[SORT_N];
#define LOAD_PAIR(s)                                                                    \
  {                                                                                     \
    diff[s] = o[s] - texelFetch(contact_texels, int(min(s, T - 1u) * C + c)).xyz;       \
    x[s] = s < T ? dot(diff[s], diff[s]) : PADDING;                                     \
    w[s] = lambda[s];                                                                   \
    slot[s] = float(s);                                                                 \
  }
    FOR_EACH_SORT_SLOT(LOAD_PAIR)
#define CE(a, b)                                             \
  {                                                          \
    bool swap = x[a] > x[b];                                 \
    float lo = min(x[a], x[b]);                              \
    x[b] = max(x[a], x[b]);                                  \
    x[a] = lo;                                               \
    float wa = swap ? w[b] : w[a];                           \
    w[b] = swap ? w[a] : w[b];                               \
    w[a] = wa;                                               \
    float sa = swap ? slot[b] : slot[a];                     \
    slot[b] = swap ? slot[a] : slot[b];                      \
    slot[a] = sa;                                            \
  }
    SORTING_NETWORK
#undef CE
    // Upwards: sums over the values below each slot (differences from the smallest, which
    // keeps the float sums small).
    float base = x[0], sum_below = 0.0, weight_below = 0.0;
    float tie_count = 0.0, tie_weight = 0.0;  // values strictly below this slot's tie group
    float count_below[SORT_N], weight_strictly_below[SORT_N], spread[SORT_N];
#define UPWARDS(s)                                                            \
  if (s < T) {                                                                \
    bool tied = s > 0u && x[s] == x[s > 0u ? s - 1u : 0u];                    \
    tie_count = tied ? tie_count : float(s);                                  \
    tie_weight = tied ? tie_weight : weight_below;                            \
    count_below[s] = tie_count;                                               \
    weight_strictly_below[s] = tie_weight;                                    \
    float y = x[s] - base;                                                    \
    spread[s] = y * float(s) - sum_below;                                     \
    sum_below += y;                                                           \
    weight_below += w[s];                                                     \
  }
    FOR_EACH_SORT_SLOT(UPWARDS)
    float sum_above = 0.0, weight_above = 0.0;
    tie_count = 0.0;
    tie_weight = 0.0;
#define DOWNWARDS(s)                                                                     \
  if (s < T) {                                                                           \
    bool tied = s + 1u < T && x[s] == x[min(s + 1u, SORT_N - 1u)];                       \
    tie_count = tied ? tie_count : float(T - 1u - s);                                    \
    tie_weight = tied ? tie_weight : weight_above;                                       \
    float y = x[s] - base;                                                               \
    energy += w[s] * (spread[s] + sum_above - y * float(T - 1u - s));                    \
    g[s] = w[s] * (count_below[s] - tie_count) + weight_strictly_below[s] - tie_weight;  \
    sum_above += y;                                                                      \
    weight_above += w[s];                                                                \
  } else {                                                                               \
    g[s] = 0.0;                                                                          \
  }
    FOR_EACH_SORT_SLOT_REVERSED(DOWNWARDS)
    // Back to frame order: sort by the original slot, carrying the gradients.
#define CE(a, b)                                   \
  {                                                \
    bool swap = slot[a] > slot[b];                 \
    float lo = min(slot[a], slot[b]);              \
    slot[b] = max(slot[a], slot[b]);               \
    slot[a] = lo;                                  \
    float ga = swap ? g[b] : g[a];                 \
    g[b] = swap ? g[a] : g[b];                     \
    g[a] = ga;                                     \
  }
    SORTING_NETWORK
#undef CE
#define ACCUMULATE(s) grad[s] += (2.0 * gp.sg_scale * g[s]) * diff[s];
    FOR_EACH_SORT_SLOT(ACCUMULATE)
  }
  if (live) {
#define STORE(s) \
  if (s < T) grad_out[((k * T + s) * gp.n_vertices) + v] = vec4(grad[s], 0.0);
    FOR_EACH_SORT_SLOT(STORE)
  }
  float total = subgroupAdd(live ? gp.sg_scale * energy : 0.0);
  uint index = (k * gl_NumWorkGroups.x + gl_WorkGroupID.x) * MAX_SUBGROUPS + gl_SubgroupID;
  if (subgroupElect()) partials[index] = total;
}
