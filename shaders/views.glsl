// Per image: T_camera_from_object (row-major 4x4), intrinsics (fx, fy, cx, cy), (scale, 0, 0, 0).
struct View {
  vec4 rows[4];
  vec4 intrinsics;
  vec4 scale;
};

// View b of a batch stored as 6 rgba32f texels (see View).
View view_at(samplerBuffer texels, uint b) {
  View v;
  for (int j = 0; j < 4; ++j) v.rows[j] = texelFetch(texels, int(6u * b) + j);
  v.intrinsics = texelFetch(texels, int(6u * b) + 4);
  v.scale = texelFetch(texels, int(6u * b) + 5);
  return v;
}
