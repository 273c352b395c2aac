#version 460
#extension GL_GOOGLE_include_directive : require
// Exact backward of the soft silhouette, one tile per subgroup, after the forward passes:
// dL/dd_f = G * (-1/sigma) * p_f * (1 - S) at each pixel (gradient_loop.glsl). G = dL/dS comes
// from the mask loss (labels + per-image scale) or, with GRAD_FROM_IMAGE, from a given image.
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(binding = 0) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 1) uniform samplerBuffer tile_texels;
layout(binding = 2) uniform samplerBuffer transmit_texels;
float transmit(uint i) { return texelFetch(transmit_texels, int(i)).x; }
layout(binding = 3) uniform usamplerBuffer labels_texels;
uint labels(uint i) { return texelFetch(labels_texels, int(i)).x; }
layout(binding = 4) uniform samplerBuffer image_loss_texels;
vec4 image_loss(uint i) { return texelFetch(image_loss_texels, int(i)); }
layout(binding = 5) uniform samplerBuffer grad_image_texels;
float grad_image(uint i) { return texelFetch(grad_image_texels, int(i)).x; }
layout(std430, binding = 6) writeonly buffer EntryGrad { float entry_grad[]; };
layout(std430, binding = 7) buffer Status { uint status[]; };
layout(binding = 8) uniform usamplerBuffer active_tiles_texels;
uint active_tiles(uint i) { return texelFetch(active_tiles_texels, int(i)).x; }
#include "active_tiles.glsl"
#include "list_triangle.glsl"
#include "labels.glsl"
#include "gradient_loop.glsl"
layout(constant_id = 13) const bool GRAD_FROM_IMAGE = false;

void main() {
  TilePixel t;
  if (!active_tile_pixel(t) || subgroup_size_mismatch()) return;
  float coef[MAX_PIXELS_PER_LANE];  // dL/dd_f = coef * p_f at each pixel
  bool any_live = false;
  float scale = GRAD_FROM_IMAGE ? 0.0 : image_loss(t.image).w;
  uint word = GRAD_FROM_IMAGE ? 0u : lane_labels(t);
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
    coef[k] = 0.0;
    if (!in_image(t, k)) continue;
    uint index = pixel_index(t, k);
    float one_minus_s = transmit(index);
    float g = GRAD_FROM_IMAGE ? grad_image(index)
                              : mask_loss_gradient(label_of(word, k), 1.0 - one_minus_s, scale);
    bool live = g != 0.0 && one_minus_s >= SATURATED;
    coef[k] = live ? -g * pc.inv_sigma * one_minus_s : 0.0;
    any_live = any_live || live;
  }
  if (subgroupAll(!any_live)) return;
  uint begin, end;
  list_range(t, begin, end);
  store_entry_gradients(t, begin, end, coef);
}
