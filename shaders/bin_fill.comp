#version 460
#extension GL_GOOGLE_include_directive : require
// Per (image, face, k): writes the face's list entries (face-major, at the scanned offsets) and
// links each into its tile's list (tile-major, at the scanned tile offsets).
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "binning.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer FaceData { vec4 face_data[]; };
layout(std430, binding = 1) readonly buffer FaceRect { uvec4 face_rect[]; };
layout(std430, binding = 2) readonly buffer TileOffset { uint tile_offset[]; };
layout(std430, binding = 3) buffer TileCursor { uint tile_cursor[]; };
layout(std430, binding = 4) readonly buffer EntryOffset { uint entry_offset[]; };
layout(std430, binding = 5) writeonly buffer EntryFace { uint entry_face[]; };
layout(std430, binding = 6) writeonly buffer TileList { uint tile_list[]; };

void main() {
  uint id = linear_workgroup() * 256u + gl_LocalInvocationID.x;
  if (id >= pc.n_images * pc.n_faces * pc.k_split) return;
  uint face = id / pc.k_split, k = id % pc.k_split;
  uint b = face / pc.n_faces;
  uvec4 rect = face_rect[face];
  Triangle tri = unpack_triangle(face_data[3u * face], face_data[3u * face + 1u],
                                 face_data[3u * face + 2u]);
  uint tiles_per_image = pc.tiles_x * pc.tiles_y;
  uint e = entry_offset[id];
  FOR_EACH_TOUCHED_TILE(rect, tri, k, {
    uint tile = b * tiles_per_image + ty * pc.tiles_x + tx;
    uint slot = atomicAdd(tile_cursor[tile], 1u);
    entry_face[e] = face;
    tile_list[tile_offset[tile] + slot] = e;
    ++e;
  })
}
