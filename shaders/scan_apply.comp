#version 460
#extension GL_GOOGLE_include_directive : require
#include "scan_params.glsl"
// `data` is bound twice: read as texels (cheap on lavapipe), written as a storage buffer. Each
// invocation reads its own elements before it writes them, and no other invocation touches them.
layout(std430, binding = 0) writeonly buffer Data { uint data[]; };
layout(binding = 1) uniform usamplerBuffer block_sums;
layout(binding = 2) uniform usamplerBuffer data_in;

void main() {
  uint block = scan_workgroup();
  if (block >= sp.n_blocks) return;
  uint base = block * SCAN_BLOCK + gl_LocalInvocationID.x * SCAN_ITEMS;
  uint values[SCAN_ITEMS];
  uint sum = 0u;
  for (uint i = 0u; i < SCAN_ITEMS; ++i) {
    values[i] = base + i < sp.n ? texelFetch(data_in, int(min(base + i, sp.n - 1u))).x : 0u;
    sum += values[i];
  }
  uint running = texelFetch(block_sums, int(block)).x + workgroup_exclusive_scan(sum);
  for (uint i = 0u; i < SCAN_ITEMS; ++i) {
    if (base + i < sp.n) data[base + i] = running;
    running += values[i];
  }
}
