// Reads list entry i (8 floats: the packed triangle, then the entry's face-major index as
// float bits) with one load per lane, lane k < 8 taking
// float k, then shares it across the subgroup. A load whose index is the same for every lane
// but not a compile-time uniform costs lavapipe a gather per float; this costs one.
// Needs `tile_words` (and `tile_offset`, for list_range) declared; must be called in
// subgroup-uniform control flow.
Triangle load_list_triangle(uint i, out uint entry) {
  float w = tile_words[8u * i + min(gl_SubgroupInvocationID, 7u)];
  vec4 t0 = vec4(subgroupBroadcast(w, 0u), subgroupBroadcast(w, 1u), subgroupBroadcast(w, 2u),
                 subgroupBroadcast(w, 3u));
  vec4 t1 = vec4(subgroupBroadcast(w, 4u), subgroupBroadcast(w, 5u), subgroupBroadcast(w, 6u), 0.0);
  entry = floatBitsToUint(subgroupBroadcast(w, 7u));
  return unpack_triangle(t0, t1);
}

// The tile's list entries for this pass.
void list_range(TilePixel t, out uint begin, out uint end) {
  uint list_begin = tile_offset[t.tile];
  uint list_end = tile_offset[t.tile + 1u];
  begin = min(list_begin + pc.seg_begin, list_end);
  end = min(list_begin + pc.seg_end, list_end);
}
