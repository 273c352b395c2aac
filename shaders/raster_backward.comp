#version 460
#extension GL_GOOGLE_include_directive : require
// Exact backward of the soft silhouette, one tile per subgroup. For every entry of the tile's
// list, dL/dd_f = G * (-1/sigma) * p_f * (1 - S) at each pixel is chained to the two vertices
// of the nearest edge, summed over the tile with subgroupAdd and stored once per entry: no
// atomics, and the sum does not depend on scheduling. G = dL/dS comes from the mask loss
// (labels + per-image scale) or, with GRAD_FROM_IMAGE, from a given image.
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "raster_params.glsl"
#include "triangle.glsl"
#include "tiles.glsl"
#include "tile_pixel.glsl"
layout(std430, binding = 0) readonly buffer TileOffset { uint tile_offset[]; };
layout(std430, binding = 1) readonly buffer TileList { float tile_words[]; };
layout(std430, binding = 2) readonly buffer Transmit { float transmit[]; };
layout(std430, binding = 3) readonly buffer Labels { uint labels[]; };
layout(std430, binding = 4) readonly buffer ImageLoss { vec4 image_loss[]; };
layout(std430, binding = 5) readonly buffer GradImage { float grad_image[]; };
layout(std430, binding = 6) writeonly buffer EntryGrad { float entry_grad[]; };
layout(std430, binding = 7) buffer Status { uint status[]; };
#include "list_triangle.glsl"
#include "labels.glsl"
layout(constant_id = 13) const bool GRAD_FROM_IMAGE = false;

void main() {
  TilePixel t = tile_pixel();
  if (!tile_exists(t)) return;
  if (gl_SubgroupSize * PIXELS_PER_LANE != TILE_W * TILE_H) {
    if (subgroupElect()) atomicOr(status[0], 1u);  // the host chose tiles for another size
    return;
  }
  float coef[MAX_PIXELS_PER_LANE];  // dL/dd_f = coef * p_f at each pixel
  bool any_live = false;
  float scale = GRAD_FROM_IMAGE ? 0.0 : image_loss[t.image].w;
  uint word = GRAD_FROM_IMAGE ? 0u : lane_labels(t);
  for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
    coef[k] = 0.0;
    if (!in_image(t, k)) continue;
    uint index = pixel_index(t, k);
    float one_minus_s = transmit[index];
    float g;
    if (GRAD_FROM_IMAGE) {
      g = grad_image[index];
    } else {
      uint label = label_of(word, k);
      float keep = label == LABEL_IGNORED ? 0.0 : 1.0;
      float ref = label == LABEL_OBJECT ? 1.0 : 0.0;
      g = scale * keep * (keep * (1.0 - one_minus_s) - ref);
    }
    bool live = g != 0.0 && one_minus_s >= SATURATED;
    coef[k] = live ? -g * pc.inv_sigma * one_minus_s : 0.0;
    any_live = any_live || live;
  }
  if (subgroupAll(!any_live)) return;

  uint list_begin = tile_offset[t.tile];
  uint list_end = tile_offset[t.tile + 1u];
  uint begin = min(list_begin + pc.seg_begin, list_end);
  uint end = min(list_begin + pc.seg_end, list_end);
  for (uint i = begin; i < end; ++i) {
    uint e;
    Triangle tri = load_list_triangle(i, e);
    vec2 ga = vec2(0.0), gb = vec2(0.0), gc = vec2(0.0);
    for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
      uint edge;
      float s;
      vec2 diff;
      float d = signed_sq_distance(pixel_centre(t, k), tri, edge, s, diff);
      float dl_dd = 0.0;
      if (d < pc.d_max) dl_dd = coef[k] / (1.0 + exp(d * pc.inv_sigma));  // coef * p_f
      // d = +-|diff|^2 with diff = p - (P0 + s (P1 - P0)):
      // dd/dP0 = -+2 diff (1 - s), dd/dP1 = -+2 diff s.
      vec2 w = (d < 0.0 ? 2.0 : -2.0) * dl_dd * diff;
      vec2 g0 = w * (1.0 - s), g1 = w * s;
      ga += edge == 0u ? g0 : (edge == 2u ? g1 : vec2(0.0));
      gb += edge == 0u ? g1 : (edge == 1u ? g0 : vec2(0.0));
      gc += edge == 1u ? g1 : (edge == 2u ? g0 : vec2(0.0));
    }
    ga = subgroupAdd(ga);
    gb = subgroupAdd(gb);
    gc = subgroupAdd(gc);
    // Lane j < 6 stores float j: one store instruction for the entry instead of six with a
    // single active lane (lavapipe turns each into a per-lane loop).
    uint lane = gl_SubgroupInvocationID;
    float mine = lane == 0u ? ga.x : lane == 1u ? ga.y : lane == 2u ? gb.x
               : lane == 3u ? gb.y : lane == 4u ? gc.x : gc.y;
    if (lane < 6u) entry_grad[6u * e + lane] = mine;
  }
}
