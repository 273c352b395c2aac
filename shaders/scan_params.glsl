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
layout(local_size_x = 256) in;
shared uint scan_shared[SCAN_THREADS];
shared uint max_shared[SCAN_THREADS];

uint scan_workgroup() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }

// Exclusive scan of one value per thread across the workgroup (Hillis-Steele, in shared memory).
uint workgroup_exclusive_scan(uint value) {
  uint lid = gl_LocalInvocationID.x;
  scan_shared[lid] = value;
  barrier();
  for (uint step = 1u; step < SCAN_THREADS; step <<= 1u) {
    uint add = lid >= step ? scan_shared[lid - step] : 0u;
    barrier();
    scan_shared[lid] += add;
    barrier();
  }
  uint inclusive = scan_shared[lid];
  barrier();
  return inclusive - value;
}

uint workgroup_max(uint value) {
  uint lid = gl_LocalInvocationID.x;
  max_shared[lid] = value;
  barrier();
  for (uint step = SCAN_THREADS / 2u; step > 0u; step >>= 1u) {
    if (lid < step) max_shared[lid] = max(max_shared[lid], max_shared[lid + step]);
    barrier();
  }
  uint m = max_shared[0];
  barrier();
  return m;
}
