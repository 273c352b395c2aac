#version 460
#extension GL_GOOGLE_include_directive : require
// Second half of E_pull (docs/method.md), for one (init, frame, fingertip region) per invocation:
// of the region's contact vertices (pull_nearest.comp), the one with the smallest d = |q| (ties to
// the earlier contact vertex) adds 0.1 lambda_f d / (fingertip regions) to the energy. An empty
// region adds 0 and still counts in the mean, as the reference code's scatter_min does. Out per
// invocation: (energy, object vertex as uint bits, 1 if it has a gradient, 0), dE/do, dE/dn: the
// gradient flows through d only (the choices are piecewise constant). A fingertip farther than the
// reach adds w reach and no gradient: it is not pulled (min(d, reach)).
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer nearest_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform usamplerBuffer region_offset_texels;
layout(std430, binding = 3) writeonly buffer PullOut { vec4 pull_out[]; };

void main() {
  uint id = gl_GlobalInvocationID.x;
  uint R = gp.n_fingertips, F = gp.n_fingertip_contacts;
  if (id >= gp.n_inits * gp.n_frames * R) return;
  uint kt = id / R, r = id % R;
  uint begin = texelFetch(region_offset_texels, int(r)).x;
  uint end = texelFetch(region_offset_texels, int(r + 1u)).x;
  float best = 3.0e38;
  uint best_at = 0u;
  for (uint c = begin; c < end; ++c) {
    uint at = 3u * (kt * F + c);
    float d = abs(texelFetch(nearest_texels, int(at)).x);
    bool better = d < best;
    best = better ? d : best;
    best_at = better ? at : best_at;
  }
  bool found = end > begin;
  vec4 head = texelFetch(nearest_texels, int(best_at));
  float lambda = texelFetch(pose_texels, int(POSE_TEXELS * kt + 3u)).y;
  float w = gp.pull_weight * lambda / float(R);
  float s = sign(head.x);
  bool pulled = found && best < gp.pull_reach;
  pull_out[3u * id] =
      vec4(found ? w * min(best, gp.pull_reach) : 0.0, head.y, pulled ? 1.0 : 0.0, 0.0);
  pull_out[3u * id + 1u] =
      vec4(pulled ? -w * s * texelFetch(nearest_texels, int(best_at + 2u)).xyz : vec3(0.0), 0.0);
  pull_out[3u * id + 2u] =
      vec4(pulled ? w * s * texelFetch(nearest_texels, int(best_at + 1u)).xyz : vec3(0.0), 0.0);
}
