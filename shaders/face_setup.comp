#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face): the screen-space triangle and the rectangle of tiles its grown bounding
// box covers (empty when the face is culled).
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer faces_texels;
uvec4 faces(uint i) { return texelFetch(faces_texels, int(i)); }
layout(binding = 1) uniform samplerBuffer projected_texels;
vec4 projected(uint i) { return texelFetch(projected_texels, int(i)); }
layout(std430, binding = 2) writeonly buffer FaceData { vec4 face_data[]; };
layout(std430, binding = 3) writeonly buffer FaceRect { uvec4 face_rect[]; };

const uvec4 EMPTY_RECT = uvec4(1u, 1u, 0u, 0u);

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_FACES) return;
  uint b = id / N_FACES;
  uvec4 f = faces(id % N_FACES);
  vec4 pa = projected(b * N_VERTICES + f.x);
  vec4 pb = projected(b * N_VERTICES + f.y);
  vec4 pcv = projected(b * N_VERTICES + f.z);
  if (min(pa.z, min(pb.z, pcv.z)) < pc.near_z) {
    face_data[2u * id + 1u] = vec4(0.0);
    face_rect[id] = EMPTY_RECT;
    return;
  }
  vec2 a = pa.xy, bb = pb.xy, c = pcv.xy;
  float area2 = cross2(bb - a, c - a);
  face_data[2u * id + 0u] = vec4(a, bb);
  face_data[2u * id + 1u] = vec4(c, sign(area2), 0.0);

  // Pixel x has its centre at x + 0.5; keep pixels whose centre is within r_max of the box.
  vec2 lo = min(a, min(bb, c)) - pc.r_max - 0.5;
  vec2 hi = max(a, max(bb, c)) + pc.r_max - 0.5;
  if (hi.x < 0.0 || hi.y < 0.0 || lo.x > float(WIDTH - 1u) || lo.y > float(HEIGHT - 1u)) {
    face_rect[id] = EMPTY_RECT;
    return;
  }
  uvec2 first = uvec2(max(ceil(lo), vec2(0.0)));
  uvec2 last = uvec2(min(floor(hi), vec2(WIDTH - 1u, HEIGHT - 1u)));
  if (first.x > last.x || first.y > last.y) {
    face_rect[id] = EMPTY_RECT;
    return;
  }
  face_rect[id] = uvec4(first.x / TILE_W, first.y / TILE_H, last.x / TILE_W, last.y / TILE_H);
}
