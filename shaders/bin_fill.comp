#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face, k): puts a key (face, the entry's face-major index) into each touched
// tile's list, at a slot taken with an atomic cursor. Slots therefore come in scheduling order;
// bin_order.comp puts every list in face order, so that the products and sums over a tile's
// faces, and with them every result, do not depend on which invocation ran first.
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "binning.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer face_data_texels;
vec4 face_data(uint i) { return texelFetch(face_data_texels, int(i)); }
layout(binding = 1) uniform usamplerBuffer face_rect_texels;
uvec4 face_rect(uint i) { return texelFetch(face_rect_texels, int(i)); }
layout(binding = 2) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(std430, binding = 3) buffer TileCursor { uint tile_cursor[]; };
layout(binding = 4) uniform usamplerBuffer entry_offset_texels;
uint entry_offset(uint i) { return texelFetch(entry_offset_texels, int(i)).x; }
layout(std430, binding = 5) writeonly buffer TileKeys { uvec2 tile_keys[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_FACES * K_SPLIT) return;
  uint face = id / K_SPLIT, k = id % K_SPLIT;
  uint b = face / N_FACES;
  uvec4 rect = face_rect(face);
  Triangle tri = unpack_triangle(face_data(2u * face), face_data(2u * face + 1u));
  uint tiles_per_image = TILES_X * TILES_Y;
  uint e = entry_offset(id);
  FOR_EACH_TOUCHED_TILE(rect, tri, k, {
    uint tile = b * tiles_per_image + ty * TILES_X + tx;
    uint slot = atomicAdd(tile_cursor[tile], 1u);
    tile_keys[tile_offset(tile) + slot] = uvec2(face, e);
    ++e;
  })
}
