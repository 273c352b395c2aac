// Whether any pixel centre of tile (tx, ty) can lie within r of the triangle: the tile's box of
// pixel centres must reach, for every edge, the half-plane grown outwards by r. Conservative.
bool tile_touches(Triangle tri, uint tx, uint ty, float r) {
  vec2 lo = vec2(tx * TILE_W, ty * TILE_H) + 0.5;
  vec2 hi = lo + vec2(TILE_W - 1u, TILE_H - 1u);
  if (tri.orient == 0.0) return true;  // degenerate: the bounding box is all we use
  vec2 p[3] = vec2[3](tri.a, tri.b, tri.c);
  for (int i = 0; i < 3; ++i) {
    vec2 e = p[(i + 1) % 3] - p[i];
    // inside-positive edge function f(q) = orient * cross(e, q - p_i) = n . q + const
    vec2 n = tri.orient * vec2(-e.y, e.x);
    vec2 best = vec2(n.x >= 0.0 ? hi.x : lo.x, n.y >= 0.0 ? hi.y : lo.y);
    float f = dot(n, best - p[i]);
    if (f < -r * length(e)) return false;
  }
  return true;
}

// Walks the tiles a face touches. Invocation k of the face's k_split invocations takes tile rows
// first.y + k, first.y + k + k_split, ..., so that no invocation loops for long. The loops test
// at the bottom: lavapipe runs a top-tested loop's body once more, masked off, at the end.
#define FOR_EACH_TOUCHED_TILE(rect, tri, k, BODY)                                   \
  if (rect.y + k <= rect.w && rect.x <= rect.z) {                                   \
    uint ty = rect.y + k;                                                           \
    do {                                                                            \
      uint tx = rect.x;                                                             \
      do {                                                                          \
        if (tile_touches(tri, tx, ty, pc.r_max)) { BODY }                           \
        ++tx;                                                                       \
      } while (tx <= rect.z);                                                       \
      ty += K_SPLIT;                                                                \
    } while (ty <= rect.w);                                                         \
  }
