#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face, k): sums the screen-space vertex gradients of the face's list entries.
#include "raster_params.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer entry_offset_texels;
uint entry_offset(uint i) { return texelFetch(entry_offset_texels, int(i)).x; }
layout(binding = 1) uniform samplerBuffer entry_grad;  // 2 texels per entry (gradient_loop.glsl)
layout(std430, binding = 2) writeonly buffer FaceGrad { vec2 face_grad[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_FACES * K_SPLIT) return;
  vec2 ga = vec2(0.0), gb = vec2(0.0), gc = vec2(0.0);
  for (uint e = entry_offset(id); e < entry_offset(id + 1u); ++e) {
    vec4 ab = texelFetch(entry_grad, int(2u * e));
    ga += ab.xy;
    gb += ab.zw;
    gc += texelFetch(entry_grad, int(2u * e + 1u)).xy;
  }
  face_grad[3u * id] = ga;
  face_grad[3u * id + 1u] = gb;
  face_grad[3u * id + 2u] = gc;
}
