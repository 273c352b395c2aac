#version 460
#extension GL_GOOGLE_include_directive : require
// Soft silhouette, one tile per subgroup: each pixel multiplies 1 - p_f over the faces of its
// tile's list (entries [seg_begin, seg_end) in this pass), p_f = sigmoid(-d_f / sigma).
// `transmit` holds the running product 1 - S across passes.
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(std430, binding = 0) readonly buffer FaceData { vec4 face_data[]; };
layout(std430, binding = 1) readonly buffer TileOffset { uint tile_offset[]; };
layout(std430, binding = 2) readonly buffer TileList { uint tile_list[]; };
layout(std430, binding = 3) readonly buffer EntryFace { uint entry_face[]; };
layout(std430, binding = 4) buffer Transmit { float transmit[]; };

void main() {
  TilePixel t = tile_pixel();
  if (!tile_exists(t)) return;
  uint list_begin = tile_offset[t.tile];
  uint list_end = tile_offset[t.tile + 1u];
  uint begin = min(list_begin + pc.seg_begin, list_end);
  uint end = min(list_begin + pc.seg_end, list_end);
  float prod = pc.seg_begin == 0u || !t.in_image ? 1.0 : transmit[t.index];
  vec2 p = vec2(t.pixel) + 0.5;
  for (uint i = begin; i < end; ++i) {
    if (prod < SATURATED) break;
    uint face = entry_face[tile_list[i]];
    Triangle tri = unpack_triangle(face_data[3u * face], face_data[3u * face + 1u],
                                   face_data[3u * face + 2u]);
    uint edge;
    float s;
    vec2 diff;
    float d = signed_sq_distance(p, tri, edge, s, diff);
    if (d < pc.d_max) prod *= 1.0 / (1.0 + exp(-d * pc.inv_sigma));
  }
  if (t.in_image) transmit[t.index] = prod;
}
