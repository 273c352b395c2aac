#version 460
#extension GL_GOOGLE_include_directive : require
// Writes the indirect dispatch sizes: for the active tiles, TILES_PER_WG subgroups per
// workgroup, spread over x and y within the device's 65,535-per-dimension guarantee; for the
// long lists' sorting steps, `pair_groups` workgroups per long tile (y, one per tile).
layout(local_size_x = 1) in;
layout(constant_id = 3) const uint TILES_PER_WG = 8;
layout(std430, binding = 0) readonly buffer ActiveTiles { uint active_tiles[]; };
layout(std430, binding = 1) writeonly buffer Args { uint args[]; };
layout(std430, binding = 2) readonly buffer LongTiles { uint long_tiles[]; };
layout(std430, binding = 3) writeonly buffer LongArgs { uint long_args[]; };
layout(push_constant) uniform DispatchArgsParams { uint pair_groups; } dp;

void main() {
  uint groups = (active_tiles[0] + TILES_PER_WG - 1u) / TILES_PER_WG;
  uint x = min(groups, 65535u);
  args[0] = x;
  args[1] = x == 0u ? 0u : (groups + x - 1u) / x;
  args[2] = 1u;
  long_args[0] = dp.pair_groups;
  long_args[1] = long_tiles[0];
  long_args[2] = 1u;
}
