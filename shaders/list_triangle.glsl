// Reads list entry i: two rgba32f texels, the packed triangle, then the entry's face-major index
// as float bits in the last component. lavapipe turns a storage-buffer load whose offset is not
// a push-constant expression into a loop over the lanes, one per component; a texel fetch is far
// cheaper (every lane fetching the same texels measured faster than fetching once and sharing
// with subgroupBroadcast). Needs `tile_texels` (and `tile_offset`, for list_range) declared.
Triangle load_list_triangle(uint i, out uint entry) {
  vec4 t0 = texelFetch(tile_texels, int(2u * i));
  vec4 t1 = texelFetch(tile_texels, int(2u * i + 1u));
  entry = floatBitsToUint(t1.w);
  return unpack_triangle(t0, vec4(t1.xyz, 0.0));
}

// The tile's list entries for this pass.
void list_range(TilePixel t, out uint begin, out uint end) {
  uint list_begin = tile_offset(t.tile);
  uint list_end = tile_offset(t.tile + 1u);
  begin = min(list_begin + pc.seg_begin, list_end);
  end = min(list_begin + pc.seg_end, list_end);
}
