#version 460
#extension GL_GOOGLE_include_directive : require
// E_push (SPEC.md) per posed object vertex: its 3 nearest contact vertices h_i (brute force,
// ties to the lower index) with normals n_i, score = mean_i (o - h_i) . n_i, energy
// 0.1 lambda_f relu(-score) / V. The neighbour choice is piecewise constant, so the gradient
// flows through the score only: -(0.1 lambda_f / V) mean_i n_i where score <= 0 (where PyTorch's
// clamp_max passes it). Fewer than 3 contact vertices: the mean is over those there are.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer posed_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform samplerBuffer contact_texels;
layout(binding = 3) uniform samplerBuffer contact_normal_texels;
layout(std430, binding = 4) writeonly buffer Grad { vec4 grad_out[]; };
layout(std430, binding = 5) writeonly buffer Partials { float partials[]; };

void main() {
  uint v = gl_GlobalInvocationID.x, kt = gl_GlobalInvocationID.y;
  bool live = v < gp.n_vertices;
  uint C = gp.n_contacts, t = kt % gp.n_frames;
  vec3 o = texelFetch(posed_texels, int(kt * gp.n_vertices + min(v, gp.n_vertices - 1u))).xyz;
  const float FAR = 3.0e38;
  float d0 = FAR, d1 = FAR, d2 = FAR;
  uint i0 = 0u, i1 = 0u, i2 = 0u;
#define VISIT(cc)                                                  \
  {                                                                \
    uint c = cc;                                                   \
    vec3 e = o - texelFetch(contact_texels, int(t * C + c)).xyz;   \
    float d = dot(e, e);                                           \
    bool b0 = d < d0, b1 = d < d1, b2 = d < d2;                    \
    d2 = b1 ? d1 : (b2 ? d : d2);                                  \
    i2 = b1 ? i1 : (b2 ? c : i2);                                  \
    d1 = b0 ? d0 : (b1 ? d : d1);                                  \
    i1 = b0 ? i0 : (b1 ? c : i1);                                  \
    d0 = b0 ? d : d0;                                              \
    i0 = b0 ? c : i0;                                              \
  }
  uint c4 = 0u;
  for (; c4 + 8u <= C; c4 += 8u) {
    VISIT(c4) VISIT(c4 + 1u) VISIT(c4 + 2u) VISIT(c4 + 3u)
    VISIT(c4 + 4u) VISIT(c4 + 5u) VISIT(c4 + 6u) VISIT(c4 + 7u)
  }
  for (; c4 < C; ++c4) VISIT(c4)
  uint near = min(C, 3u);
  uint idx[3] = uint[3](i0, i1, i2);
  float score = 0.0;
  vec3 normal_sum = vec3(0.0);
  for (uint i = 0u; i < near; ++i) {
    int at = int(t * C + idx[i]);
    vec3 n = texelFetch(contact_normal_texels, at).xyz;
    score += dot(o - texelFetch(contact_texels, at).xyz, n);
    normal_sum += n;
  }
  float lambda = texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y;
  float w = gp.push_weight * lambda / float(gp.n_vertices);
  float inv_near = near > 0u ? 1.0 / float(near) : 0.0;
  score *= inv_near;
  bool pushing = near > 0u && score <= 0.0;
  if (live) grad_out[kt * gp.n_vertices + v] = vec4(pushing ? -w * inv_near * normal_sum : vec3(0.0), 0.0);
  float total = subgroupAdd(live && pushing ? -w * score : 0.0);
  uint index = (kt * gl_NumWorkGroups.x + gl_WorkGroupID.x) * MAX_SUBGROUPS + gl_SubgroupID;
  if (subgroupElect()) partials[index] = total;
}
