// Reads list entry i (two rgba32f texels: the packed triangle, then the entry's face-major index
// as float bits in the last component): lanes 0 and 1 fetch one texel each and share them with
// subgroupBroadcast. lavapipe turns a storage-buffer load whose offset is not a push-constant
// expression into a loop over the lanes, one per component; a texel fetch costs less.
// Needs `tile_texels` (and `tile_offset`, for list_range) declared; must be called in
// subgroup-uniform control flow.
Triangle load_list_triangle(uint i, out uint entry) {
  vec4 v = texelFetch(tile_texels, int(2u * i + min(gl_SubgroupInvocationID, 1u)));
  vec4 t0 = subgroupBroadcast(v, 0u);
  vec4 t1 = subgroupBroadcast(v, 1u);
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
