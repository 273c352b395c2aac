#version 460
#extension GL_GOOGLE_include_directive : require
// Gathers face-corner gradients into vertices. Each vertex's (face, corner) incidences are cut
// into pieces of bounded length so no loop gets long.
//   mode 0: per (image, piece), sum the corner gradients of the piece's incidences (all k).
//   mode 1: per (image, vertex), sum its pieces and chain d(u, v)/d(x, y, z) of the projection
//           u = fx x / z + cx, v = fy y / z + cy into camera-frame gradients.
//   mode 2: as mode 1, and zero for images whose E_mask was clamped (image_loss.w == 0).
#include "raster_params.glsl"
#include "views.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer pieces_texels;
uvec4 pieces(uint i) { return texelFetch(pieces_texels, int(i)); }  // (begin, end, 0, 0)
layout(binding = 1) uniform usamplerBuffer incidence_texels;
uint incidence(uint i) { return texelFetch(incidence_texels, int(i)).x; }  // face * 4 + corner
layout(binding = 2) uniform usamplerBuffer vertex_pieces_texels;
uint vertex_pieces(uint i) { return texelFetch(vertex_pieces_texels, int(i)).x; }  // nv + 1
layout(binding = 3) uniform samplerBuffer face_grad_texels;
vec2 face_grad(uint i) { return texelFetch(face_grad_texels, int(i)).xy; }
layout(std430, binding = 4) buffer PieceGrad { vec2 piece_grad[]; };
layout(binding = 5) uniform samplerBuffer projected_texels;
vec4 projected(uint i) { return texelFetch(projected_texels, int(i)); }
layout(binding = 6) uniform samplerBuffer view_texels;
layout(std430, binding = 7) writeonly buffer VertexGrad { vec4 vertex_grad[]; };
layout(binding = 8) uniform samplerBuffer image_loss_texels;
vec4 image_loss(uint i) { return texelFetch(image_loss_texels, int(i)); }

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (pc.mode == 0u) {
    if (id >= pc.n_images * N_PIECES) return;
    uint b = id / N_PIECES;
    uvec4 piece = pieces(id % N_PIECES);
    vec2 sum = vec2(0.0);
    for (uint i = piece.x; i < piece.y; ++i) {
      uint face = incidence(i) >> 2u, corner = incidence(i) & 3u;
      uint first = (b * N_FACES + face) * K_SPLIT;
      for (uint k = 0u; k < K_SPLIT; ++k) sum += face_grad(3u * (first + k) + corner);
    }
    piece_grad[id] = sum;
    return;
  }
  if (id >= pc.n_images * N_VERTICES) return;
  uint b = id / N_VERTICES, v = id % N_VERTICES;
  vec2 g = vec2(0.0);
  for (uint i = vertex_pieces(v); i < vertex_pieces(v + 1u); ++i) g += piece_grad[b * N_PIECES + i];
  vec3 out_grad = vec3(0.0);
  if (pc.mode == 2u && image_loss(b).w == 0.0) g = vec2(0.0);
  if (g != vec2(0.0)) {
    vec4 q = projected(id);
    vec4 k = texelFetch(view_texels, int(6u * b) + 4);  // View.intrinsics
    float inv_z = 1.0 / q.z;
    out_grad = vec3(g.x * k.x * inv_z, g.y * k.y * inv_z,
                    -(g.x * (q.x - k.z) + g.y * (q.y - k.w)) * inv_z);
  }
  vertex_grad[id] = vec4(out_grad, 0.0);
}
