#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face, k): counts the tiles this invocation bins the face into, and counts the
// face in each of those tiles' lists.
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "binning.glsl"
layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer face_data_texels;
vec4 face_data(uint i) { return texelFetch(face_data_texels, int(i)); }
layout(binding = 1) uniform usamplerBuffer face_rect_texels;
uvec4 face_rect(uint i) { return texelFetch(face_rect_texels, int(i)); }
layout(std430, binding = 2) buffer TileCount { uint tile_count[]; };
layout(std430, binding = 3) writeonly buffer EntryCount { uint entry_count[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * N_FACES * K_SPLIT) return;
  uint face = id / K_SPLIT, k = id % K_SPLIT;
  uint b = face / N_FACES;
  uvec4 rect = face_rect(face);
  vec4 t0 = face_data(2u * face), t1 = face_data(2u * face + 1u);
  Triangle tri = unpack_triangle(t0, t1);
  uint tiles_per_image = TILES_X * TILES_Y;
  uint n = 0u;
  FOR_EACH_TOUCHED_TILE(rect, tri, k, {
    atomicAdd(tile_count[b * tiles_per_image + ty * TILES_X + tx], 1u);
    ++n;
  })
  entry_count[id] = n;
}
