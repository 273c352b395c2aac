// Raster passes run only over tiles whose lists are not empty: `active_tiles` holds their count
// and then their indices (tile_classify.comp), and the pass is dispatched indirectly for that
// many subgroups. lavapipe runs a loop's body at least once, masked, even when it has nothing
// to do, so empty tiles skipped this way cost nothing. Needs `active_tiles` declared.
// False for the spare subgroups of the last workgroup.
bool active_tile_pixel(out TilePixel t) {
  uint slot = dispatched_tile();
  bool listed = slot < active_tiles(0u);
  t = tile_pixel_of(listed ? active_tiles(slot + 1u) : 0u);
  return listed;
}
