#version 460
#extension GL_GOOGLE_include_directive : require
// Per tile (one subgroup each): appends tiles whose lists are not empty to `active_tiles`
// (count first), and stores every tile's mask-loss partial sums as if nothing covered it
// (S = 0); the raster passes overwrite them for the active tiles.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "raster_params.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(binding = 0) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 1) uniform usamplerBuffer labels_texels;
uint labels(uint i) { return texelFetch(labels_texels, int(i)).x; }
layout(std430, binding = 2) buffer ActiveTiles { uint active_tiles[]; };
layout(std430, binding = 3) writeonly buffer TilePartials { vec2 tile_partials[]; };
#include "labels.glsl"
layout(constant_id = 13) const bool WITH_LOSS = false;

void main() {
  TilePixel t = tile_pixel_of(dispatched_tile());
  if (!tile_exists(t)) return;
  if (tile_offset(t.tile + 1u) > tile_offset(t.tile) && subgroupElect())
    active_tiles[atomicAdd(active_tiles[0], 1u) + 1u] = t.tile;
  if (!WITH_LOSS) return;
  uint word = lane_labels(t);
  vec2 mine = vec2(0.0);
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k)
    if (in_image(t, k)) mine += loss_terms(label_of(word, k), 0.0);
  vec2 total = subgroupAdd(mine);
  if (subgroupElect()) tile_partials[t.tile] = total;
}
