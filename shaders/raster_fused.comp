#version 460
#extension GL_GOOGLE_include_directive : require
// Mask loss forward and backward in one pass, for tiles whose whole list fits one pass: the
// product 1 - S (transmittance_loop.glsl), the tile's loss partial sums, then the gradient
// (gradient_loop.glsl) with dE/dS scaled by the host's per-image factor (2 / (sum ref + 1e-7)
// or 2). Saves the backward pass's re-reading of every pixel; the clamp of E_mask at 100 is
// applied afterwards to the vertex gradients. With STORE_SILHOUETTE it also stores 1 - S.
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(binding = 0) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 1) uniform samplerBuffer tile_texels;
layout(std430, binding = 2) writeonly buffer Transmit { float transmit[]; };
layout(binding = 3) uniform usamplerBuffer labels_texels;
uint labels(uint i) { return texelFetch(labels_texels, int(i)).x; }
layout(std430, binding = 4) writeonly buffer TilePartials { vec2 tile_partials[]; };
layout(binding = 5) uniform samplerBuffer image_scale_texels;
float image_scale(uint i) { return texelFetch(image_scale_texels, int(i)).x; }
layout(std430, binding = 6) writeonly buffer EntryGrad { float entry_grad[]; };
layout(std430, binding = 7) buffer Status { uint status[]; };
layout(binding = 8) uniform usamplerBuffer active_tiles_texels;
uint active_tiles(uint i) { return texelFetch(active_tiles_texels, int(i)).x; }
#include "active_tiles.glsl"
#include "list_triangle.glsl"
#include "labels.glsl"
#include "transmittance_loop.glsl"
#include "gradient_loop.glsl"
layout(constant_id = 13) const bool STORE_SILHOUETTE = false;

void main() {
  TilePixel t;
  if (!active_tile_pixel(t) || subgroup_size_mismatch()) return;
  uint begin, end;
  list_range(t, begin, end);
  float prod[MAX_PIXELS_PER_LANE];
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k) prod[k] = 1.0;
  multiply_transmittance(t, begin, end, prod);

  uint word = lane_labels(t);
  float scale = image_scale(t.image);
  float coef[MAX_PIXELS_PER_LANE];
  vec2 mine = vec2(0.0);
  bool any_live = false;
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
    coef[k] = 0.0;
    if (!in_image(t, k)) continue;
    if (STORE_SILHOUETTE) transmit[pixel_index(t, k)] = prod[k];
    uint label = label_of(word, k);
    mine += loss_terms(label, 1.0 - prod[k]);
    float g = mask_loss_gradient(label, 1.0 - prod[k], scale);
    bool live = g != 0.0 && prod[k] >= SATURATED;
    coef[k] = live ? -g * pc.inv_sigma * prod[k] : 0.0;
    any_live = any_live || live;
  }
  vec2 total = subgroupAdd(mine);
  if (subgroupElect()) tile_partials[t.tile] = total;
  if (subgroupAll(!any_live)) return;
  store_entry_gradients(t, begin, end, coef);
}
