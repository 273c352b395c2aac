// The tile of this subgroup and the pixel of this invocation. A workgroup holds TILES_PER_WG
// subgroups; each subgroup is one tile of TILE_W x TILE_H = gl_SubgroupSize pixels.
#extension GL_KHR_shader_subgroup_basic : require
layout(constant_id = 0) const uint WORKGROUP_SIZE = 64;
layout(constant_id = 3) const uint TILES_PER_WG = 8;
layout(local_size_x_id = 0) in;

struct TilePixel {
  uint tile;   // over all tiles of the chunk
  uint image;
  uvec2 pixel;
  bool in_image;
  uint index;  // over all pixels of the chunk (valid when in_image)
};

TilePixel tile_pixel() {
  TilePixel t;
  t.tile = linear_workgroup() * TILES_PER_WG + gl_SubgroupID;
  uint tiles_per_image = TILES_X * TILES_Y;
  t.image = t.tile / tiles_per_image;
  uint local_tile = t.tile % tiles_per_image;
  uint lane = gl_SubgroupInvocationID;
  t.pixel = uvec2((local_tile % TILES_X) * TILE_W + lane % TILE_W,
                  (local_tile / TILES_X) * TILE_H + lane / TILE_W);
  t.in_image = t.image < pc.n_images && t.pixel.x < WIDTH && t.pixel.y < HEIGHT;
  t.index = (t.image * HEIGHT + t.pixel.y) * WIDTH + t.pixel.x;
  return t;
}

bool tile_exists(TilePixel t) { return t.image < pc.n_images; }

// Below this, 1 - S is treated as 0: S differs from 1 by less than float rounding matters here,
// and the pixel's gradient, proportional to 1 - S, is negligible.
const float SATURATED = 1e-7;

