#version 460
#extension GL_GOOGLE_include_directive : require
// Poses and projects every object vertex of every image: proj = (u, v, z_camera, 0) in pixels.
#include "raster_params.glsl"
#include "views.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Vertices { vec4 vertices[]; };
layout(std430, binding = 1) readonly buffer Views { View views[]; };
layout(std430, binding = 2) writeonly buffer Projected { vec4 projected[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_VERTICES) return;
  uint b = id / N_VERTICES;
  vec4 v = vec4(vertices[id % N_VERTICES].xyz * views[b].scale.x, 1.0);
  vec3 cam = vec3(dot(views[b].rows[0], v), dot(views[b].rows[1], v), dot(views[b].rows[2], v));
  vec4 k = views[b].intrinsics;
  float inv_z = cam.z > 0.0 ? 1.0 / cam.z : 0.0;
  projected[id] = vec4(k.x * cam.x * inv_z + k.z, k.y * cam.y * inv_z + k.w, cam.z, 0.0);
}
