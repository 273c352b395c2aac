// Push constants shared by the renderer's passes; mirrors RasterParams in silhouette_renderer.cpp.
layout(push_constant) uniform RasterParams {
  uint n_images;   // images in this chunk
  uint n_vertices;
  uint n_faces;
  uint width;
  uint height;
  uint tiles_x;
  uint tiles_y;
  uint k_split;    // invocations per face while binning, so no loop gets long
  float inv_sigma; // 1 / sigma_px
  float d_max;     // squared-distance cut-off (px^2) beyond which an outside face is skipped
  float r_max;     // sqrt(d_max), plus a safety margin, for conservative binning
  float near_z;    // faces with a vertex nearer than this (metres) are skipped
  uint seg_begin;  // this pass handles entries [seg_begin, seg_end) of every tile list
  uint seg_end;
  uint mode;
  uint n_pieces;
} pc;

const uint MODE_FORWARD_ONLY = 0u;
const uint MODE_FORWARD_LOSS = 1u;     // forward also sums the mask-loss partials per tile
const uint MODE_LOSS_NORMALIZED = 0u;  // E_mask of SPEC.md
const uint MODE_LOSS_SUM_SQUARES = 1u; // plain sum over pixels of (keep*S - ref)^2
const uint MODE_GRAD_FROM_LABELS = 0u;
const uint MODE_GRAD_FROM_IMAGE = 1u;

// Linear invocation index over a 2D grid of workgroups (the grid is 2D only to respect the
// device's per-dimension workgroup-count limit).
uint linear_workgroup() { return gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x; }
