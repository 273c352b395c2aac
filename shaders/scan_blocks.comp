#version 460
#extension GL_GOOGLE_include_directive : require
#include "scan_params.glsl"
layout(std430, binding = 0) buffer BlockSums { uint block_sums[]; };
layout(std430, binding = 1) readonly buffer BlockMax { uint block_max[]; };
layout(std430, binding = 2) buffer Data { uint data[]; };
layout(std430, binding = 3) buffer Results { uint results[]; };

void main() {
  uint lid = gl_LocalInvocationID.x;
  uint per_thread = (sp.n_blocks + SCAN_THREADS - 1u) / SCAN_THREADS;
  uint first = lid * per_thread;
  uint sum = 0u, mx = 0u;
  for (uint i = 0u; i < per_thread; ++i) {
    if (first + i < sp.n_blocks) {
      sum += block_sums[first + i];
      mx = max(mx, block_max[first + i]);
    }
  }
  uint running = workgroup_exclusive_scan(sum);
  uint m = workgroup_max(mx);
  for (uint i = 0u; i < per_thread; ++i) {
    if (first + i < sp.n_blocks) {
      uint v = block_sums[first + i];
      block_sums[first + i] = running;
      running += v;
    }
  }
  if (lid == SCAN_THREADS - 1u) {
    data[sp.n] = running;
    results[sp.result_index] = running;
    results[sp.result_index + 1u] = m;
  }
}
