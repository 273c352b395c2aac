// Per image: T_camera_from_object (row-major 4x4), intrinsics (fx, fy, cx, cy), (scale, 0, 0, 0).
struct View {
  vec4 rows[4];
  vec4 intrinsics;
  vec4 scale;
};
