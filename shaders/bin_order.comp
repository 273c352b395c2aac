#version 460
#extension GL_GOOGLE_include_directive : require
// One subgroup per active tile: writes the tile's list in face order from the keys bin_fill.comp
// left in scheduling order, so that the products and sums over a tile's faces, and with them
// every result, do not depend on which invocation ran first. Each entry is the triangle itself,
// so raster loops read in order, and the entry's face-major index, where the backward pass
// stores its gradient. A list up to RANKED_LIST_LENGTH long is ranked here: an entry's slot is
// the number of the tile's keys with a smaller face (a face enters a tile's list once, so slots
// are distinct), each lane ranking OWN entries per pass over the keys, which it reads a subgroup
// at a time and shares by shuffles. Longer lists' keys are already sorted (bin_sort_step.comp).
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "raster_params.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
#include "list_order.glsl"
layout(binding = 0) uniform usamplerBuffer tile_key_texels;
uvec2 tile_key(uint i) { return texelFetch(tile_key_texels, int(i)).xy; }
layout(binding = 1) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 2) uniform samplerBuffer face_data_texels;
vec4 face_data(uint i) { return texelFetch(face_data_texels, int(i)); }
layout(std430, binding = 3) writeonly buffer TileList { vec4 tile_list[]; };
layout(binding = 4) uniform usamplerBuffer active_tiles_texels;
uint active_tiles(uint i) { return texelFetch(active_tiles_texels, int(i)).x; }
#include "active_tiles.glsl"

const uint OWN = 4u;
const uint NO_FACE = 0xffffffffu;

void write_entry(uint slot, uvec2 key) {
  tile_list[2u * slot] = face_data(2u * key.x);
  tile_list[2u * slot + 1u] = vec4(face_data(2u * key.x + 1u).xyz, uintBitsToFloat(key.y));
}

void main() {
  TilePixel t;
  if (!active_tile_pixel(t)) return;
  uint begin = tile_offset(t.tile), end = tile_offset(t.tile + 1u);
  uint lane = gl_SubgroupInvocationID, stride = gl_SubgroupSize;
  // Loops test at the bottom (an active tile's list is not empty): lavapipe runs a top-tested
  // loop's body once more, masked off.
  uint first = begin;
  if (end - begin > RANKED_LIST_LENGTH) {
    do {
      if (first + lane < end) write_entry(first + lane, tile_key(first + lane));
      first += stride;
    } while (first < end);
    return;
  }
  do {
    uvec2 own[OWN];
    uint rank[OWN];
    for (uint m = 0u; m < OWN; ++m) {
      own[m] = tile_key(min(first + m * stride + lane, end - 1u));
      rank[m] = 0u;
    }
    uint i = begin;
    do {
      uint shared_face = i + lane < end ? tile_key(i + lane).x : NO_FACE;
      for (uint j = 0u; j < stride; ++j) {
        uint face = subgroupShuffle(shared_face, j);
        for (uint m = 0u; m < OWN; ++m) rank[m] += face < own[m].x ? 1u : 0u;
      }
      i += stride;
    } while (i < end);
    for (uint m = 0u; m < OWN; ++m)
      if (first + m * stride + lane < end) write_entry(begin + rank[m], own[m]);
    first += OWN * stride;
  } while (first < end);
}
