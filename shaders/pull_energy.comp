#version 460
#extension GL_GOOGLE_include_directive : require
// E_pull (SPEC.md) for one (init, frame, fingertip region) per invocation: each contact vertex h
// of the region takes its nearest posed object vertex o (brute force, ties to the lower index),
// whose normal is n = R n_object; d = |(h - o) . n|; the region keeps its smallest d (ties to
// the earlier contact vertex) and adds 0.1 lambda_f d / (fingertip regions) to the energy. An
// empty region adds 0 and still counts in the mean, as the reference code's scatter_min does.
// Out per invocation: (energy, object vertex as uint bits, 1 if it has a gradient, 0), dE/do,
// dE/dn: the gradient flows through d only (the choices are piecewise constant).
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer posed_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform samplerBuffer contact_texels;
layout(binding = 3) uniform samplerBuffer object_normal_texels;
layout(binding = 4) uniform usamplerBuffer region_offset_texels;
layout(std430, binding = 5) writeonly buffer PullOut { vec4 pull_out[]; };

void main() {
  uint id = gl_GlobalInvocationID.x;
  uint R = gp.n_fingertips;
  if (id >= gp.n_inits * gp.n_frames * R) return;
  uint kt = id / R, r = id % R, t = kt % gp.n_frames, V = gp.n_vertices, C = gp.n_contacts;
  uint begin = texelFetch(region_offset_texels, int(r)).x;
  uint end = texelFetch(region_offset_texels, int(r + 1u)).x;
  const float FAR = 3.0e38;
  float best = FAR, best_q = 0.0;
  uint best_v = 0u;
  vec3 best_arm = vec3(0.0), best_n = vec3(0.0);  // h - o and n of the best pair
  for (uint c = begin; c < end; ++c) {
    vec3 h = texelFetch(contact_texels, int(t * C + c)).xyz;
    float nearest = FAR;
    uint nv = 0u;
    for (uint v = 0u; v < V; ++v) {
      vec3 e = h - texelFetch(posed_texels, int(kt * V + v)).xyz;
      float d = dot(e, e);
      bool closer = d < nearest;
      nearest = closer ? d : nearest;
      nv = closer ? v : nv;
    }
    vec3 arm = h - texelFetch(posed_texels, int(kt * V + nv)).xyz;
    vec3 n0 = texelFetch(object_normal_texels, int(nv)).xyz;
    int pose = int(POSE_TEXELS * kt);
    vec3 n = vec3(dot(texelFetch(pose_texels, pose).xyz, n0),
                  dot(texelFetch(pose_texels, pose + 1).xyz, n0),
                  dot(texelFetch(pose_texels, pose + 2).xyz, n0));
    float q = dot(arm, n);
    bool better = abs(q) < best;
    best = better ? abs(q) : best;
    best_q = better ? q : best_q;
    best_v = better ? nv : best_v;
    best_arm = better ? arm : best_arm;
    best_n = better ? n : best_n;
  }
  bool found = end > begin;
  float lambda = texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y;
  float w = gp.pull_weight * lambda / float(R);
  float s = sign(best_q);
  pull_out[3u * id] = vec4(found ? w * best : 0.0, uintBitsToFloat(best_v), found ? 1.0 : 0.0, 0.0);
  pull_out[3u * id + 1u] = vec4(found ? -w * s * best_n : vec3(0.0), 0.0);
  pull_out[3u * id + 2u] = vec4(found ? w * s * best_arm : vec3(0.0), 0.0);
}
