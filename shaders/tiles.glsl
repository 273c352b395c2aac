// Tile size: a tile is TILE_W x TILE_H pixels, one subgroup (tile_pixel.glsl).
layout(constant_id = 1) const uint TILE_W = 4;
layout(constant_id = 2) const uint TILE_H = 2;
