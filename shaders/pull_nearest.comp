#version 460
#extension GL_GOOGLE_include_directive : require
// First half of E_pull (docs/method.md): for one (init, frame, fingertip-region contact vertex h)
// per invocation, its nearest posed object vertex o (ties to the lower index), whose normal is n =
// R n_object, and q = (h - o) . n. The search is brute force over clusters of object vertices:
// first the cluster whose posed bounding sphere is nearest, then every other cluster whose sphere
// is not farther than the nearest vertex found. A skipped cluster cannot hold the nearest vertex or
// a tie, so the result is the brute-force one; a margin far above float rounding keeps the bound on
// the safe side. Out per invocation: (q, o's index as uint bits, 0, 0), h - o, n.
#include "geometry_params.glsl"
layout(local_size_x = 64) in;
layout(binding = 0) uniform samplerBuffer posed_texels;  // vertex order
layout(binding = 1) uniform samplerBuffer pose_texels;
layout(binding = 2) uniform samplerBuffer contact_texels;
layout(binding = 3) uniform samplerBuffer object_normal_texels;
layout(binding = 4) uniform samplerBuffer cluster_sphere_texels;  // object frame: centre, radius
layout(binding = 5) uniform usamplerBuffer cluster_offset_texels;
layout(binding = 6) uniform samplerBuffer posed_clustered_texels;  // cluster order, index in w
layout(std430, binding = 7) writeonly buffer Nearest { vec4 nearest_out[]; };

void main() {
  uint j = gl_GlobalInvocationID.x, kt = gl_GlobalInvocationID.y;
  uint F = gp.n_fingertip_contacts, V = gp.n_vertices;
  if (j >= F) return;
  uint t = kt % gp.n_frames;
  vec3 h = texelFetch(contact_texels, int(t * gp.n_contacts + j)).xyz;
  int pose = int(POSE_TEXELS * kt);
  vec4 row0 = texelFetch(pose_texels, pose), row1 = texelFetch(pose_texels, pose + 1);
  vec4 row2 = texelFetch(pose_texels, pose + 2);
  float scale = texelFetch(pose_texels, pose + 3).x;
  const float FAR = 3.0e38;
  float nearest = FAR;
  uint nv = 0u;
#define GAP(k)                                                                                 \
  {                                                                                            \
    vec4 sphere = texelFetch(cluster_sphere_texels, int(k));                                   \
    vec4 c = vec4(scale * sphere.xyz, 1.0);                                                    \
    gap = length(h - vec3(dot(row0, c), dot(row1, c), dot(row2, c))) - scale * sphere.w;       \
    gap = max(gap, 0.0);                                                                       \
  }
#define VISIT(k)                                                                        \
  {                                                                                     \
    uint end = texelFetch(cluster_offset_texels, int(k + 1u)).x;                        \
    for (uint i = texelFetch(cluster_offset_texels, int(k)).x; i < end; ++i) {          \
      vec4 o = texelFetch(posed_clustered_texels, int(kt * V + i));                     \
      uint v = floatBitsToUint(o.w);                                                    \
      vec3 e = h - o.xyz;                                                               \
      float d = dot(e, e);                                                              \
      bool closer = d < nearest || (d == nearest && v < nv);                            \
      nearest = closer ? d : nearest;                                                   \
      nv = closer ? v : nv;                                                             \
    }                                                                                   \
  }
  float gap, first_gap = FAR;
  uint first = 0u;
  for (uint k = 0u; k < gp.n_clusters; ++k) {
    GAP(k)
    first = gap < first_gap ? k : first;
    first_gap = min(gap, first_gap);
  }
  VISIT(first)
  for (uint k = 0u; k < gp.n_clusters; ++k) {
    GAP(k)
    if (k != first && gap * gap * 0.9999 <= nearest) VISIT(k)
  }
  vec3 arm = h - texelFetch(posed_texels, int(kt * V + nv)).xyz;
  vec3 n0 = texelFetch(object_normal_texels, int(nv)).xyz;
  vec3 n = vec3(dot(row0.xyz, n0), dot(row1.xyz, n0), dot(row2.xyz, n0));
  uint at = 3u * (kt * F + j);
  nearest_out[at] = vec4(dot(arm, n), uintBitsToFloat(nv), 0.0, 0.0);
  nearest_out[at + 1u] = vec4(arm, 0.0);
  nearest_out[at + 2u] = vec4(n, 0.0);
}
