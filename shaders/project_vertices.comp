#version 460
#extension GL_GOOGLE_include_directive : require
// Poses and projects every object vertex of every image: proj = (u, v, z_camera, 0) in pixels.
#include "raster_params.glsl"
#include "views.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer vertices_texels;
vec4 vertices(uint i) { return texelFetch(vertices_texels, int(i)); }
layout(binding = 1) uniform samplerBuffer view_texels;
layout(std430, binding = 2) writeonly buffer Projected { vec4 projected[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_VERTICES) return;
  uint b = id / N_VERTICES;
  View view = view_at(view_texels, b);
  vec4 v = vec4(vertices(id % N_VERTICES).xyz * view.scale.x, 1.0);
  vec3 cam = vec3(dot(view.rows[0], v), dot(view.rows[1], v), dot(view.rows[2], v));
  vec4 k = view.intrinsics;
  float inv_z = cam.z > 0.0 ? 1.0 / cam.z : 0.0;
  projected[id] = vec4(k.x * cam.x * inv_z + k.z, k.y * cam.y * inv_z + k.w, cam.z, 0.0);
}
