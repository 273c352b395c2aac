// The tile of this subgroup and the pixels of this invocation. A workgroup holds TILES_PER_WG
// subgroups; each subgroup is one tile of TILE_W x TILE_H pixels, and each invocation takes
// PIXELS_PER_LANE of them, one above the other, so that every list entry a subgroup loads
// serves TILE_W x TILE_H pixels (lavapipe's subgroups are only 8 wide).
#extension GL_KHR_shader_subgroup_basic : require
layout(constant_id = 0) const uint WORKGROUP_SIZE = 64;
layout(constant_id = 3) const uint TILES_PER_WG = 8;
layout(constant_id = 12) const uint PIXELS_PER_LANE = 1;
const uint MAX_PIXELS_PER_LANE = 8;
layout(local_size_x_id = 0) in;

struct TilePixel {
  uint tile;    // over all tiles of the chunk
  uint image;
  uvec2 first;  // this invocation's first pixel
};

// The subgroup's index among all subgroups of the dispatch.
uint dispatched_tile() { return linear_workgroup() * TILES_PER_WG + gl_SubgroupID; }

TilePixel tile_pixel_of(uint tile) {
  TilePixel t;
  t.tile = tile;
  uint tiles_per_image = TILES_X * TILES_Y;
  t.image = t.tile / tiles_per_image;
  uint local_tile = t.tile % tiles_per_image;
  uint lane = gl_SubgroupInvocationID;
  t.first = uvec2((local_tile % TILES_X) * TILE_W + lane % TILE_W,
                  (local_tile / TILES_X) * TILE_H + lane / TILE_W);
  return t;
}

// Pixel k (< PIXELS_PER_LANE) of this invocation.
uvec2 lane_pixel(TilePixel t, uint k) {
  return t.first + uvec2(0u, k * (TILE_H / PIXELS_PER_LANE));
}
// Its centre; computed where used rather than kept in an array, since x86 has only 16 vector
// registers for the whole loop.
vec2 pixel_centre(TilePixel t, uint k) { return vec2(lane_pixel(t, k)) + 0.5; }
bool in_image(TilePixel t, uint k) {
  uvec2 q = lane_pixel(t, k);
  return t.image < pc.n_images && q.x < WIDTH && q.y < HEIGHT;
}
// Over all pixels of the chunk; meaningful when in_image.
uint pixel_index(TilePixel t, uint k) {
  uvec2 q = lane_pixel(t, k);
  return (t.image * HEIGHT + q.y) * WIDTH + q.x;
}

// Below this, 1 - S is treated as 0: S differs from 1 by less than float rounding matters here,
// and the pixel's gradient, proportional to 1 - S, is negligible.
const float SATURATED = 1e-7;
