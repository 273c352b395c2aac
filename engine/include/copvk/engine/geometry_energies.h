#pragma once
// The hand-object energies of a hand segment (docs/method.md, "Energies"): E_SG, E_push and
// E_pull with their gradients, for K initialisations x T frames in one call, on the GPU.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "copvk/engine/context.h"

namespace copvk {

// The hand over a segment's T frames, in the hand frame. Contact vertices are the regions' index
// lists concatenated in order (a vertex in two regions appears twice, as in the reference code);
// the first `fingertip_regions` regions are the fingertips that E_pull averages.
struct HandContacts {
  std::uint32_t frames = 0;
  std::vector<std::uint32_t> region_offsets;  // regions + 1: region r is [offsets[r], offsets[r+1])
  std::uint32_t fingertip_regions = 5;
  std::vector<float> positions;      // T x C x 3, metres
  std::vector<float> normals;        // T x C x 3, unit (angle-weighted vertex normals)
  std::vector<float> frame_weights;  // T: lambda_f, the crop's focal length in pixels

  std::uint32_t contacts() const { return region_offsets.empty() ? 0 : region_offsets.back(); }
};

struct GeometryTerms {
  bool stable_grasp = true;  // E_SG (docs/method.md: off in unstable segments by default)
  bool push = true;
  bool pull = true;
  // Multipliers on top of the paper's weights (1 for E_SG, 0.1 for E_push and E_pull), applied
  // to the energies and their gradients alike.
  float stable_grasp_weight = 1.0f;
  float physical_weight = 1.0f;  // E_push and E_pull
  // A fingertip region adds min(d, pull_reach) to E_pull (metres): one farther off the object
  // than this is not pulled onto it. Infinity is the paper's E_pull.
  float pull_reach = std::numeric_limits<float>::infinity();
};

struct GeometryResult {
  // Per initialisation, summed over frames, weights included.
  std::vector<double> stable_grasp, push, pull;
  // K x T x V x 3: dE/dV for every posed object vertex (hand frame), all enabled terms.
  std::vector<float> grad_vertices;
  // E_pull also moves through the normal of the nearest object vertex: dE/dn of posed normal n
  // = R n_object of `vertex` at pose `pose` (k T + t); at most fingertip_regions per pose.
  struct NormalGradient {
    std::uint32_t pose, vertex;
    std::array<float, 3> grad;
  };
  std::vector<NormalGradient> grad_normals;
};

class GeometryEnergies {
 public:
  // The object mesh in its own frame: vertices and their unit normals (angle-weighted), xyz each.
  // Normals of a posed vertex are R n: a rigid pose with a uniform positive scale maps the
  // angle-weighted normals of the mesh onto those of the posed mesh exactly.
  GeometryEnergies(const Context& context, std::span<const float> object_vertices,
                   std::span<const float> object_normals);
  ~GeometryEnergies();
  GeometryEnergies(const GeometryEnergies&) = delete;
  GeometryEnergies& operator=(const GeometryEnergies&) = delete;

  static constexpr std::uint32_t kMaxFrames = 128;

  std::uint32_t vertex_count() const;
  // Uploads the segment's hand; evaluate() then works on its T frames.
  void set_hand(const HandContacts& hand);
  // `poses`: K x T T_hand_from_object, row-major 4x4, (k, t) at k T + t; `scales`: K.
  GeometryResult evaluate(std::span<const std::array<float, 16>> poses,
                          std::span<const float> scales, const GeometryTerms& terms = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace copvk
