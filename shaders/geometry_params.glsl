// Per dispatch of the hand-object energies; mirrors GeometryParams in geometry_energies.cpp.
// Poses are K inits x T frames, (k, t) at k * T + t; posed object vertices at (k * T + t) * V + v;
// contact vertices of frame t at t * C + c.
layout(push_constant) uniform GeometryParams {
  uint n_inits;      // K
  uint n_frames;     // T
  uint n_vertices;   // V, object vertices
  uint n_contacts;   // C, contact-region hand vertices (all regions, concatenated)
  uint n_fingertips; // regions whose minimum E_pull averages (5)
  float sg_scale;    // 1 / (T C V): E_SG's mean over (t2, c, v)
  float push_weight; // 0.1
  float pull_weight; // 0.1
  uint n_fingertip_contacts; // contact vertices of the fingertip regions, which come first
  uint n_clusters;   // clusters of object vertices for E_pull's nearest-vertex search
  uint frame;        // the frame of a per-frame dispatch (E_push)
  float pull_reach;  // E_pull's per-fingertip distance counts up to this (metres; may be inf)
} gp;

// A pose texel block: rows of R | t (T_hand_from_object), then (scale, lambda_f, 0, 0).
const uint POSE_TEXELS = 4u;
// Energy partial sums are stored per subgroup at this stride per workgroup of 64 invocations,
// enough for any subgroup size; the host zeroes them and adds them all.
const uint MAX_SUBGROUPS = 64u;
