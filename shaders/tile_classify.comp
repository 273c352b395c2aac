#version 460
#extension GL_GOOGLE_include_directive : require
// Per tile: appends tiles whose lists are not empty to `active_tiles`, and those whose lists
// are too long to rank in one subgroup to `long_tiles` (each list's count first). The host has
// already stored every tile's mask-loss partial sums for S = 0 (nothing covering it); the raster
// passes overwrite them for the active tiles.
#include "raster_params.glsl"
#include "list_order.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer tile_offset;
layout(std430, binding = 1) buffer ActiveTiles { uint active_tiles[]; };
layout(std430, binding = 2) buffer LongTiles { uint long_tiles[]; };

void main() {
  uint tile = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (tile >= pc.n_images * TILES_X * TILES_Y) return;
  uint length = texelFetch(tile_offset, int(tile + 1u)).x - texelFetch(tile_offset, int(tile)).x;
  if (length > 0u) active_tiles[atomicAdd(active_tiles[0], 1u) + 1u] = tile;
  if (length > RANKED_LIST_LENGTH) long_tiles[atomicAdd(long_tiles[0], 1u) + 1u] = tile;
}
