#version 460
// Hard, depth-tested rasterisation (the synthetic-data generator's masks and images), one
// invocation per triangle, in two passes over the same code so that both compute bit-identical
// depths: MODE_DEPTH keeps the nearest depth per pixel (atomicMin on the float's bits, which
// order like the floats for positive values), MODE_FACE then keeps, among the triangles at that
// depth, the lowest index — deterministic whatever order the invocations run in.
// A pixel belongs to a triangle when its centre (x + 0.5, y + 0.5) lies inside or on an edge;
// depth is interpolated perspective-correctly (1/z is affine in the image).
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Vertices { vec4 vertices[]; };  // camera frame
layout(std430, binding = 1) readonly buffer Faces { uint faces[]; };         // 3 per triangle
layout(std430, binding = 2) buffer Depth { uint depth_bits[]; };
layout(std430, binding = 3) buffer FaceAt { uint face_at[]; };

layout(push_constant) uniform DepthRasterParams {
  float fx, fy, cx, cy;
  uint width, height, n_faces, mode;
  float near_z;
} pc;

const uint MODE_DEPTH = 0u;

float edge(vec2 a, vec2 b, vec2 p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); }

void main() {
  uint f = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 64u;
  if (f >= pc.n_faces) return;
  vec3 v[3];
  vec2 s[3];
  for (int i = 0; i < 3; ++i) {
    v[i] = vertices[faces[3u * f + uint(i)]].xyz;
    if (!(v[i].z >= pc.near_z)) return;
    s[i] = vec2(pc.fx * v[i].x / v[i].z + pc.cx, pc.fy * v[i].y / v[i].z + pc.cy);
  }
  float area = edge(s[0], s[1], s[2]);
  if (area == 0.0 || isnan(area) || isinf(area)) return;
  float orient = sign(area);
  vec2 lo = min(min(s[0], s[1]), s[2]), hi = max(max(s[0], s[1]), s[2]);
  int x0 = max(int(ceil(lo.x - 0.5)), 0), x1 = min(int(floor(hi.x - 0.5)), int(pc.width) - 1);
  int y0 = max(int(ceil(lo.y - 0.5)), 0), y1 = min(int(floor(hi.y - 0.5)), int(pc.height) - 1);
  vec3 inv_z = vec3(1.0 / v[0].z, 1.0 / v[1].z, 1.0 / v[2].z);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      vec2 p = vec2(float(x) + 0.5, float(y) + 0.5);
      vec3 w = orient * vec3(edge(s[1], s[2], p), edge(s[2], s[0], p), edge(s[0], s[1], p));
      if (w.x < 0.0 || w.y < 0.0 || w.z < 0.0) continue;
      float z = (w.x + w.y + w.z) / dot(w, inv_z);
      uint pixel = uint(y) * pc.width + uint(x);
      uint bits = floatBitsToUint(z);
      if (pc.mode == MODE_DEPTH)
        atomicMin(depth_bits[pixel], bits);
      else if (bits == depth_bits[pixel])
        atomicMin(face_at[pixel], f);
    }
  }
}
