#version 460
#extension GL_GOOGLE_include_directive : require
// Object vertices posed into the hand frame for every (init, frame): R (s v) + t, in vertex
// order, and again in cluster order (culling_bounds.h) with the vertex index in w as uint bits,
// so that E_pull's search reads a cluster's vertices contiguously.
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer vertex_texels;
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform usamplerBuffer cluster_vertex_texels;
layout(std430, binding = 3) writeonly buffer Posed { vec4 posed[]; };
layout(std430, binding = 4) writeonly buffer PosedClustered { vec4 posed_clustered[]; };

vec3 pose_vertex(uint v, uint kt) {
  vec4 p = vec4(texelFetch(vertex_texels, int(v)).xyz, 1.0);
  int base = int(POSE_TEXELS * kt);
  p.xyz *= texelFetch(pose_texels, base + 3).x;
  return vec3(dot(texelFetch(pose_texels, base), p), dot(texelFetch(pose_texels, base + 1), p),
              dot(texelFetch(pose_texels, base + 2), p));
}

void main() {
  uint i = gl_GlobalInvocationID.x, kt = gl_GlobalInvocationID.y;
  if (i >= gp.n_vertices) return;
  posed[kt * gp.n_vertices + i] = vec4(pose_vertex(i, kt), 0.0);
  uint v = texelFetch(cluster_vertex_texels, int(i)).x;
  posed_clustered[kt * gp.n_vertices + i] = vec4(pose_vertex(v, kt), uintBitsToFloat(v));
}
