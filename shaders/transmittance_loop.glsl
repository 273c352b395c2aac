// Multiplies each of the invocation's pixels' 1 - S by 1 - p_f for list entries [begin, end) of
// its tile. Saturation is checked per block of entries: a vote on every entry costs more than
// it saves on meshes like the EPIC mug, while dense meshes still stop early.
// Needs `tile_texels`; call in subgroup-uniform control flow.
void multiply_transmittance(TilePixel t, uint begin, uint end,
                            inout float prod[MAX_PIXELS_PER_LANE]) {
  // Loops test at the bottom: lavapipe runs a loop's body once more, masked off, when a
  // top-tested condition fails, so `for` would pay one extra entry per tile and loop.
  const uint BLOCK = 32u;
  if (begin >= end) return;
  uint block = begin;
  do {
    bool saturated = true;
    for (uint k = 0u; k < PIXELS_PER_LANE; ++k) saturated = saturated && prod[k] < SATURATED;
    if (subgroupAll(saturated)) break;
    uint block_end = min(block + BLOCK, end);
    float denominator[MAX_PIXELS_PER_LANE];
    for (uint k = 0u; k < PIXELS_PER_LANE; ++k) denominator[k] = 1.0;
    uint i = block;
    do {
      uint entry;
      Triangle tri = load_list_triangle(i, entry);
      for (uint k = 0u; k < PIXELS_PER_LANE; ++k) {
        uint edge;
        float s;
        vec2 diff;
        float d = signed_sq_distance(pixel_centre(t, k), tri, edge, s, diff);
        // 1 - p_f = 1 / (1 + e), e = exp(-d / sigma): keep the denominators' product and divide
        // once per block (an overflow to infinity is the right limit, 1 - S = 0).
        if (d < pc.d_max) denominator[k] *= 1.0 + exp(-d * pc.inv_sigma);
      }
      ++i;
    } while (i < block_end);
    for (uint k = 0u; k < PIXELS_PER_LANE; ++k) prod[k] /= denominator[k];
    block += BLOCK;
  } while (block < end);
}
