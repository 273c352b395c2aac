// Target labels in tile order: one uint per (tile, lane) holds 2 bits for each of the lane's
// pixels k (bits 2k, 2k+1): 0 background, 1 object, 2 ignored. One load per lane instead of one
// per pixel. Needs `labels` declared.
const uint LABEL_OBJECT = 1u;
const uint LABEL_IGNORED = 2u;
uint lane_labels(TilePixel t) {
  return labels(t.tile * gl_SubgroupSize + gl_SubgroupInvocationID);
}
uint label_of(uint lane_word, uint k) { return (lane_word >> (2u * k)) & 3u; }

// A pixel's terms of the mask loss: ((keep * S - ref)^2, ref).
vec2 loss_terms(uint label, float s) {
  float keep = label == LABEL_IGNORED ? 0.0 : 1.0;
  float ref = label == LABEL_OBJECT ? 1.0 : 0.0;
  float r = keep * s - ref;
  return vec2(r * r, ref);
}

// dE/dS of the mask loss at a pixel: scale * keep * (keep * S - ref).
float mask_loss_gradient(uint label, float s, float scale) {
  float keep = label == LABEL_IGNORED ? 0.0 : 1.0;
  float ref = label == LABEL_OBJECT ? 1.0 : 0.0;
  return scale * keep * (keep * s - ref);
}
