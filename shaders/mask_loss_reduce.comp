#version 460
#extension GL_GOOGLE_include_directive : require
// One workgroup per image: E = min(100, sum (keep*S - ref)^2 / (sum ref + 1e-7)) (normalized mode)
// or the plain sum of squares; also dE/dS's scale: dE/dS_p = scale * keep * (keep * S_p - ref_p).
#include "raster_params.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer tile_partials_texels;
vec2 tile_partials(uint i) { return texelFetch(tile_partials_texels, int(i)).xy; }
layout(std430, binding = 1) writeonly buffer ImageLoss { vec4 image_loss[]; };
shared vec2 partial[256];

void main() {
  uint b = linear_workgroup();
  if (b >= pc.n_images) return;
  uint lid = gl_LocalInvocationID.x;
  uint tiles_per_image = TILES_X * TILES_Y;
  vec2 sum = vec2(0.0);
  for (uint i = lid; i < tiles_per_image; i += 256u) sum += tile_partials(b * tiles_per_image + i);
  partial[lid] = sum;
  barrier();
  for (uint step = 128u; step > 0u; step >>= 1u) {
    if (lid < step) partial[lid] += partial[lid + step];
    barrier();
  }
  if (lid != 0u) return;
  float squares = partial[0].x, ref = partial[0].y;
  if (pc.mode == MODE_LOSS_NORMALIZED) {
    float normalized = squares / (ref + 1e-7);
    bool clamped = normalized >= 100.0;
    image_loss[b] = vec4(min(normalized, 100.0), squares, ref, clamped ? 0.0 : 2.0 / (ref + 1e-7));
  } else {
    image_loss[b] = vec4(squares, squares, ref, 2.0);
  }
}
