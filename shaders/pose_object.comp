#version 460
#extension GL_GOOGLE_include_directive : require
// Object vertices posed into the hand frame for every (init, frame): R (s v) + t.
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer vertex_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(std430, binding = 2) writeonly buffer Posed { vec4 posed[]; };

void main() {
  uint v = gl_GlobalInvocationID.x, kt = gl_GlobalInvocationID.y;
  if (v >= gp.n_vertices) return;
  vec4 p = vec4(texelFetch(vertex_texels, int(v)).xyz, 1.0);
  int base = int(POSE_TEXELS * kt);
  p.xyz *= texelFetch(pose_texels, base + 3).x;
  posed[kt * gp.n_vertices + v] =
      vec4(dot(texelFetch(pose_texels, base), p), dot(texelFetch(pose_texels, base + 1), p),
           dot(texelFetch(pose_texels, base + 2), p), 0.0);
}
