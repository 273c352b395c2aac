#version 460
#extension GL_GOOGLE_include_directive : require
#include "scan_params.glsl"
layout(std430, binding = 0) buffer Data { uint data[]; };
layout(std430, binding = 1) readonly buffer BlockSums { uint block_sums[]; };

void main() {
  uint block = scan_workgroup();
  if (block >= sp.n_blocks) return;
  uint base = block * SCAN_BLOCK + gl_LocalInvocationID.x * SCAN_ITEMS;
  uint values[SCAN_ITEMS];
  uint sum = 0u;
  for (uint i = 0u; i < SCAN_ITEMS; ++i) {
    values[i] = base + i < sp.n ? data[base + i] : 0u;
    sum += values[i];
  }
  uint running = block_sums[block] + workgroup_exclusive_scan(sum);
  for (uint i = 0u; i < SCAN_ITEMS; ++i) {
    if (base + i < sp.n) data[base + i] = running;
    running += values[i];
  }
}
