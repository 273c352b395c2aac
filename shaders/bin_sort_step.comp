#version 460
#extension GL_GOOGLE_include_directive : require
// One step of a bitonic sort, by face, of every long tile list's keys (workgroup row y: long
// tile y), in the form whose comparators all put the smaller key first: a list of n keys sorts
// as if padded with infinite keys to a power of two, and a comparator that reaches the padding
// leaves the real key where it is. A merge's first step pairs each block's ends (offset i with
// block end - 1 - i); the steps after it pair keys at halving distances.
layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer tile_offset_texels;
uint tile_offset(uint i) { return texelFetch(tile_offset_texels, int(i)).x; }
layout(binding = 1) uniform usamplerBuffer long_tiles_texels;
uint long_tiles(uint i) { return texelFetch(long_tiles_texels, int(i)).x; }
// The keys, read as texels (lavapipe loads a storage buffer at a per-lane offset one lane at a
// time); a step reads and writes each key in one invocation only.
layout(binding = 2) uniform usamplerBuffer key_texels;
uvec2 key(uint i) { return texelFetch(key_texels, int(i)).xy; }
layout(std430, binding = 3) writeonly buffer TileKeys { uvec2 tile_keys[]; };
layout(push_constant) uniform SortStep {
  uint block_log2;     // log2 of the block length, for a merge's first step; 0 otherwise
  uint distance_log2;  // log2 of the comparator distance, for the steps after it
} step;

void main() {
  uint tile = long_tiles(gl_WorkGroupID.y + 1u);
  uint begin = tile_offset(tile), n = tile_offset(tile + 1u) - begin;
  uint q = gl_GlobalInvocationID.x, i, l;
  // Lengths are powers of two: shifts and masks, not the per-lane divisions lavapipe would run.
  if (step.block_log2 > 0u) {
    uint half_log2 = step.block_log2 - 1u, offset = q & ((1u << half_log2) - 1u);
    uint start = (q >> half_log2) << step.block_log2;
    i = start + offset;
    l = start + (1u << step.block_log2) - 1u - offset;
  } else {
    uint d = step.distance_log2;
    i = ((q >> d) << (d + 1u)) + (q & ((1u << d) - 1u));
    l = i + (1u << d);
  }
  if (l >= n) return;
  uvec2 a = key(begin + i), b = key(begin + l);
  if (a.x > b.x) {
    tile_keys[begin + i] = b;
    tile_keys[begin + l] = a;
  }
}
