#version 460
#extension GL_GOOGLE_include_directive : require
#include "scan_params.glsl"
layout(binding = 0) uniform usamplerBuffer data;
layout(std430, binding = 1) writeonly buffer BlockSums { uint block_sums[]; };
layout(std430, binding = 2) writeonly buffer BlockMax { uint block_max[]; };

void main() {
  uint block = scan_workgroup();
  if (block >= sp.n_blocks) return;  // uniform per workgroup
  uint base = block * SCAN_BLOCK + gl_LocalInvocationID.x * SCAN_ITEMS;
  uint sum = 0u, mx = 0u;
  for (uint i = 0u; i < SCAN_ITEMS; ++i) {
    uint v = base + i < sp.n ? texelFetch(data, int(min(base + i, sp.n - 1u))).x : 0u;
    sum += v;
    mx = max(mx, v);
  }
  uint total = workgroup_exclusive_scan(sum) + sum;
  uint m = workgroup_max(mx);
  if (gl_LocalInvocationID.x == SCAN_THREADS - 1u) block_sums[block] = total;
  if (gl_LocalInvocationID.x == 0u) block_max[block] = m;
}
