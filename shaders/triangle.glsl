// Screen-space triangle as the passes store it: 2 vec4, t0 = (Ax, Ay, Bx, By), t1 = (Cx, Cy,
// orient, 0), with orient the sign of twice the signed area (0 for a degenerate triangle, which
// has no inside). Per (image, face) in face_data, and copied next to every tile-list entry so
// the raster loops read memory in order.
struct Triangle {
  vec2 a;
  vec2 b;
  vec2 c;
  float orient;
  vec3 inv_len2;
};

float inverse_or_zero(float x) { return x > 0.0 ? 1.0 / x : 0.0; }

Triangle unpack_triangle(vec4 t0, vec4 t1) {
  Triangle tri;
  tri.a = t0.xy;
  tri.b = t0.zw;
  tri.c = t1.xy;
  tri.orient = t1.z;
  vec2 ab = tri.b - tri.a, bc = tri.c - tri.b, ca = tri.a - tri.c;
  tri.inv_len2 = vec3(inverse_or_zero(dot(ab, ab)), inverse_or_zero(dot(bc, bc)),
                      inverse_or_zero(dot(ca, ca)));
  return tri;
}

float cross2(vec2 u, vec2 v) { return u.x * v.y - u.y * v.x; }

// Signed squared distance (px^2) from p to the triangle, negative inside. Also returns which
// edge is nearest (0: AB, 1: BC, 2: CA), the parameter t of the nearest point on it and
// p minus that nearest point: what the backward pass needs.
float signed_sq_distance(vec2 p, Triangle tri, out uint edge, out float t, out vec2 diff) {
  vec2 pa = p - tri.a, pb = p - tri.b, pc = p - tri.c;
  vec2 ab = tri.b - tri.a, bc = tri.c - tri.b, ca = tri.a - tri.c;
  float t0 = clamp(dot(pa, ab) * tri.inv_len2.x, 0.0, 1.0);
  float t1 = clamp(dot(pb, bc) * tri.inv_len2.y, 0.0, 1.0);
  float t2 = clamp(dot(pc, ca) * tri.inv_len2.z, 0.0, 1.0);
  vec2 q0 = pa - t0 * ab, q1 = pb - t1 * bc, q2 = pc - t2 * ca;
  float d0 = dot(q0, q0), d1 = dot(q1, q1), d2 = dot(q2, q2);
  edge = 0u;
  t = t0;
  diff = q0;
  float best = d0;
  if (d1 < best) { best = d1; edge = 1u; t = t1; diff = q1; }
  if (d2 < best) { best = d2; edge = 2u; t = t2; diff = q2; }
  bool inside = tri.orient != 0.0 && tri.orient * cross2(ab, pa) >= 0.0 &&
                tri.orient * cross2(bc, pb) >= 0.0 && tri.orient * cross2(ca, pc) >= 0.0;
  return inside ? -best : best;
}
