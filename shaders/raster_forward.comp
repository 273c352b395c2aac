#version 460
#extension GL_GOOGLE_include_directive : require
// Soft silhouette, one tile per subgroup: each pixel multiplies 1 - p_f over the faces of its
// tile's list (entries [seg_begin, seg_end) in this pass), p_f = sigmoid(-d_f / sigma).
// `transmit` holds the running product 1 - S across passes. With WITH_LOSS, each tile also
// stores its sums of (keep * S - ref)^2 and ref for the mask loss. The variants are
// specialization constants so that lavapipe, which runs both sides of every branch, never
// issues a load the variant does not need.
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(binding = 0) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 1) uniform samplerBuffer tile_texels;
layout(std430, binding = 2) buffer Transmit { float transmit[]; };
layout(binding = 3) uniform usamplerBuffer labels_texels;
uint labels(uint i) { return texelFetch(labels_texels, int(i)).x; }
layout(std430, binding = 4) writeonly buffer TilePartials { vec2 tile_partials[]; };
layout(binding = 5) uniform usamplerBuffer active_tiles_texels;
uint active_tiles(uint i) { return texelFetch(active_tiles_texels, int(i)).x; }
#include "active_tiles.glsl"
#include "list_triangle.glsl"
#include "labels.glsl"
#include "transmittance_loop.glsl"
layout(constant_id = 13) const bool FIRST_PASS = true;
layout(constant_id = 14) const bool WITH_LOSS = false;

void main() {
  TilePixel t;
  if (!active_tile_pixel(t)) return;
  uint begin, end;
  list_range(t, begin, end);
  float prod[MAX_PIXELS_PER_LANE];
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k)
    prod[k] = FIRST_PASS || !in_image(t, k) ? 1.0 : transmit[pixel_index(t, k)];
  multiply_transmittance(t, begin, end, prod);
  uint word = WITH_LOSS ? lane_labels(t) : 0u;
  vec2 mine = vec2(0.0);
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
    if (!in_image(t, k)) continue;
    transmit[pixel_index(t, k)] = prod[k];
    mine += loss_terms(label_of(word, k), 1.0 - prod[k]);
  }
  if (!WITH_LOSS) return;
  // Every pass rewrites the partials; the last pass leaves the final ones.
  vec2 total = subgroupAdd(mine);
  if (subgroupElect()) tile_partials[t.tile] = total;
}
