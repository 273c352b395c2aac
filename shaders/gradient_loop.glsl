// For list entries [begin, end) of the tile: dL/dd_f = coef * p_f at each pixel, chained to
// the two vertices of the nearest edge, summed over the tile with subgroupAdd and stored once
// per entry (face-major, 8 floats = two rgba32f texels for face_gradients: A, B, C, 2 unused):
// no atomics, and the sum does not depend on scheduling.
// Needs `tile_texels` and `entry_grad`; call in subgroup-uniform control flow.
void store_entry_gradients(TilePixel t, uint begin, uint end, float coef[MAX_PIXELS_PER_LANE]) {
  if (begin >= end) return;
  uint i = begin;
  do {  // bottom-tested, see multiply_transmittance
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
    // Lane j < 6 stores float j: one store instruction for the entry instead of six.
    uint lane = gl_SubgroupInvocationID;
    float mine = lane == 0u ? ga.x : lane == 1u ? ga.y : lane == 2u ? gb.x
               : lane == 3u ? gb.y : lane == 4u ? gc.x : gc.y;
    if (lane < 6u) entry_grad[8u * e + lane] = mine;
    ++i;
  } while (i < end);
}

// Flags a device that ran the shader with another subgroup size than the host planned tiles for.
bool subgroup_size_mismatch() {
  if (gl_SubgroupSize * PIXELS_PER_LANE == TILE_W * TILE_H) return false;
  if (subgroupElect()) atomicOr(status[0], 1u);
  return true;
}
