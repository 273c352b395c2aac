// What stays fixed for a renderer is a specialization constant, so that lavapipe divides by
// constants (a multiply) instead of running one scalar integer division per lane; these mirror
// the specialization list in silhouette_renderer.cpp. Ids 0-3 are the tile shape (tiles.glsl,
// tile_pixel.glsl).
layout(constant_id = 4) const uint N_VERTICES = 1;
layout(constant_id = 5) const uint N_FACES = 1;
layout(constant_id = 6) const uint WIDTH = 1;
layout(constant_id = 7) const uint HEIGHT = 1;
layout(constant_id = 8) const uint TILES_X = 1;
layout(constant_id = 9) const uint TILES_Y = 1;
layout(constant_id = 10) const uint K_SPLIT = 1;  // invocations per face while binning
layout(constant_id = 11) const uint N_PIECES = 1;  // vertex incidence pieces

// Per dispatch; mirrors RasterParams in silhouette_renderer.cpp.
layout(push_constant) uniform RasterParams {
  uint n_images;   // images in this chunk
  float inv_sigma; // 1 / sigma_px
  float d_max;     // squared-distance cut-off (px^2) beyond which an outside face is skipped
  float r_max;     // sqrt(d_max), plus a safety margin, for conservative binning
  float near_z;    // faces with a vertex nearer than this (metres) are skipped
  uint seg_begin;  // this pass handles entries [seg_begin, seg_end) of every tile list
  uint seg_end;
  uint mode;
} pc;

// mask_loss_reduce: mode 0 is E_mask (docs/method.md), mode 1 the plain sum of (keep*S - ref)^2.
const uint MODE_LOSS_NORMALIZED = 0u;

// Linear invocation index over a 2D grid of workgroups (the grid is 2D only to respect the
// device's per-dimension workgroup-count limit).
uint linear_workgroup() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }
