#version 460
#extension GL_GOOGLE_include_directive : require
// Writes the indirect dispatch size for the active tiles: TILES_PER_WG subgroups per workgroup,
// spread over x and y within the device's 65,535-per-dimension guarantee.
layout(local_size_x = 1) in;
layout(constant_id = 3) const uint TILES_PER_WG = 8;
layout(std430, binding = 0) readonly buffer ActiveTiles { uint active_tiles[]; };
layout(std430, binding = 1) writeonly buffer Args { uint args[]; };

void main() {
  uint groups = (active_tiles[0] + TILES_PER_WG - 1u) / TILES_PER_WG;
  uint x = min(groups, 65535u);
  args[0] = x;
  args[1] = x == 0u ? 0u : (groups + x - 1u) / x;
  args[2] = 1u;
}
