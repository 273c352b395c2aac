#version 460
#extension GL_GOOGLE_include_directive : require
// Per tile: sum of (keep * S - ref)^2 and of ref over the tile's pixels.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "raster_params.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(std430, binding = 0) readonly buffer Transmit { float transmit[]; };
layout(std430, binding = 1) readonly buffer Labels { uint labels[]; };
layout(std430, binding = 2) writeonly buffer TilePartials { vec2 tile_partials[]; };
#include "labels.glsl"

void main() {
  TilePixel t = tile_pixel();
  if (!tile_exists(t)) return;
  vec2 mine = vec2(0.0);
  if (t.in_image) {
    uint label = label_at(t.index);
    float keep = label == LABEL_IGNORED ? 0.0 : 1.0;
    float ref = label == LABEL_OBJECT ? 1.0 : 0.0;
    float r = keep * (1.0 - transmit[t.index]) - ref;
    mine = vec2(r * r, ref);
  }
  vec2 total = subgroupAdd(mine);
  if (subgroupElect()) tile_partials[t.tile] = total;
}
