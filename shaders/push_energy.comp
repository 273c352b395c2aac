#version 460
#extension GL_GOOGLE_include_directive : require
// E_push (docs/method.md) per posed object vertex: its 3 nearest contact vertices h_i (brute force,
// ties to the lower index) with normals n_i, score = mean_i (o - h_i) . n_i, energy
// 0.1 lambda_f relu(-score) / V. The neighbour choice is piecewise constant, so the gradient
// flows through the score only: -(0.1 lambda_f / V) mean_i n_i where score <= 0 (where PyTorch's
// clamp_max passes it). Fewer than 3 contact vertices: the mean is over those there are.
// One dispatch per frame (gp.frame), whose contact vertices are a uniform buffer; the loop over
// them is unrolled (CONTACTS is a specialization constant), so every load has a constant offset
// and lavapipe makes it once per subgroup rather than once per lane.
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_control_flow_attributes : require
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint CONTACTS = 1u;
layout(binding = 0) uniform samplerBuffer posed_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(std140, binding = 2) uniform FrameContacts { vec4 frame_contact[CONTACTS]; };
layout(binding = 3) uniform samplerBuffer contact_normal_texels;
layout(std430, binding = 4) writeonly buffer Grad { vec4 grad_out[]; };
layout(std430, binding = 5) writeonly buffer Partials { float partials[]; };

struct Nearest3 {
  float d0, d1, d2;
  uint i0, i1, i2;
};

// Insertion of (d, c) by compare-exchanges: each mask is used as soon as it is made, so that few
// are live at once (llvmpipe keeps them in AVX-512's 8 mask registers and spills the rest).
// Strict comparisons keep ties in index order, as brute force has them.
void visit(inout Nearest3 n, vec3 o, vec3 h, uint c) {
  vec3 e = o - h;
  float d = dot(e, e);
  bool in2 = d < n.d2;
  n.d2 = in2 ? d : n.d2;
  n.i2 = in2 ? c : n.i2;
  bool up1 = n.d2 < n.d1;
  float d1 = up1 ? n.d2 : n.d1;
  uint i1 = up1 ? n.i2 : n.i1;
  n.d2 = up1 ? n.d1 : n.d2;
  n.i2 = up1 ? n.i1 : n.i2;
  bool up0 = d1 < n.d0;
  n.d1 = up0 ? n.d0 : d1;
  n.i1 = up0 ? n.i0 : i1;
  n.d0 = up0 ? d1 : n.d0;
  n.i0 = up0 ? i1 : n.i0;
}

// E_push of one posed vertex o from its 3 nearest contact vertices; dE/do into grad.
float push_of(vec3 o, Nearest3 n, uint kt, uint t, out vec3 grad) {
  uint C = gp.n_contacts, near = min(C, 3u);
  uint idx[3] = uint[3](n.i0, n.i1, n.i2);
  float score = 0.0;
  vec3 normal_sum = vec3(0.0);
  for (uint i = 0u; i < near; ++i) {
    vec3 nh = texelFetch(contact_normal_texels, int(t * C + idx[i])).xyz;
    score += dot(o - frame_contact[idx[i]].xyz, nh);
    normal_sum += nh;
  }
  float lambda = texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y;
  float w = gp.push_weight * lambda / float(gp.n_vertices);
  float inv_near = near > 0u ? 1.0 / float(near) : 0.0;
  score *= inv_near;
  bool pushing = near > 0u && score <= 0.0;
  grad = pushing ? -w * inv_near * normal_sum : vec3(0.0);
  return pushing ? -w * score : 0.0;
}

// Two object vertices per invocation share each contact vertex's load.
void main() {
  uint t = gp.frame, kt = gl_GlobalInvocationID.y * gp.n_frames + t, V = gp.n_vertices;
  uint v0 = 2u * gl_GlobalInvocationID.x, v1 = v0 + 1u;
  vec3 o0 = texelFetch(posed_texels, int(kt * V + min(v0, V - 1u))).xyz;
  vec3 o1 = texelFetch(posed_texels, int(kt * V + min(v1, V - 1u))).xyz;
  const float FAR = 3.0e38;
  Nearest3 n0 = Nearest3(FAR, FAR, FAR, 0u, 0u, 0u), n1 = n0;
  [[unroll]] for (uint c = 0u; c < CONTACTS; ++c) {
    vec3 h = frame_contact[c].xyz;
    visit(n0, o0, h, c);
    visit(n1, o1, h, c);
  }
  vec3 g0, g1;
  float e0 = push_of(o0, n0, kt, t, g0), e1 = push_of(o1, n1, kt, t, g1);
  if (v0 < V) grad_out[kt * V + v0] = vec4(g0, 0.0);
  if (v1 < V) grad_out[kt * V + v1] = vec4(g1, 0.0);
  float total = subgroupAdd((v0 < V ? e0 : 0.0) + (v1 < V ? e1 : 0.0));
  uint index = (kt * gl_NumWorkGroups.x + gl_WorkGroupID.x) * MAX_SUBGROUPS + gl_SubgroupID;
  if (subgroupElect()) partials[index] = total;
}
