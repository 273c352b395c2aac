#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face, k): puts the face into each touched tile's list (tile-major, at the scanned
// tile offsets): the triangle itself, so raster loops read in order, and the entry's face-major
// index (the scanned per-face offsets), where the backward pass stores its gradient.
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
layout(std430, binding = 5) writeonly buffer TileList { vec4 tile_list[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_FACES * K_SPLIT) return;
  uint face = id / K_SPLIT, k = id % K_SPLIT;
  uint b = face / N_FACES;
  uvec4 rect = face_rect(face);
  vec4 t0 = face_data(2u * face), t1 = face_data(2u * face + 1u);
  Triangle tri = unpack_triangle(t0, t1);
  uint tiles_per_image = TILES_X * TILES_Y;
  uint e = entry_offset(id);
  FOR_EACH_TOUCHED_TILE(rect, tri, k, {
    uint tile = b * tiles_per_image + ty * TILES_X + tx;
    uint slot = atomicAdd(tile_cursor[tile], 1u);
    uint position = tile_offset(tile) + slot;
    tile_list[2u * position] = t0;
    tile_list[2u * position + 1u] = vec4(t1.xyz, uintBitsToFloat(e));
    ++e;
  })
}
