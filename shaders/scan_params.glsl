// Exclusive prefix sum of n uints in place, in blocks of SCAN_BLOCK elements:
// scan_reduce (block sums and maxima) -> scan_blocks (one workgroup scans the block sums and
// writes data[n] = total, result = (total, max)) -> scan_apply (in-block scans plus offsets).
layout(push_constant) uniform ScanParams {
  uint n;
  uint n_blocks;
  uint result_index;  // where in `results` this scan puts (total, max)
} sp;
const uint SCAN_THREADS = 256u;
const uint SCAN_ITEMS = 8u;
const uint SCAN_BLOCK = SCAN_THREADS * SCAN_ITEMS;
#extension GL_KHR_shader_subgroup_arithmetic : require
layout(local_size_x = 256) in;
shared uint scan_shared[SCAN_THREADS];
shared uint max_shared[SCAN_THREADS];

uint scan_workgroup() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

// Exclusive scan of one value per thread across the workgroup: subgroup scans, then one
// invocation scans the subgroup totals. Two barriers instead of a Hillis-Steele ladder: lavapipe
// runs each barrier as a switch between the workgroup's subgroups.
uint workgroup_exclusive_scan(uint value) {
  uint inclusive = subgroupInclusiveAdd(value);
  if (gl_SubgroupInvocationID == gl_SubgroupSize - 1u) scan_shared[gl_SubgroupID] = inclusive;
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    uint running = 0u;
    for (uint i = 0u; i < gl_NumSubgroups; ++i) {
      uint total = scan_shared[i];
      scan_shared[i] = running;
      running += total;
    }
  }
  barrier();
  uint result = scan_shared[gl_SubgroupID] + inclusive - value;
  barrier();
  return result;
}

uint workgroup_max(uint value) {
  uint m = subgroupMax(value);
  if (subgroupElect()) max_shared[gl_SubgroupID] = m;
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    uint best = 0u;
    for (uint i = 0u; i < gl_NumSubgroups; ++i) best = max(best, max_shared[i]);
    max_shared[0] = best;
  }
  barrier();
  uint result = max_shared[0];
  barrier();
  return result;
}
