#pragma once
// E_pull's premise checked on ground truth: E_pull draws every fingertip region of the hand onto
// the object, so where the exact hands leave fingertips off the surface, its minimum lies away
// from the true pose.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "hit/bundle.h"

namespace copvk::hit {

// Per side with both a ground-truth hand and a hand topology, per frame: for each fingertip
// region, how far (m) its vertex nearest the object's surface is from it, 0 where one lies
// inside. A frame without a ground-truth object pose or camera has an empty list. Throws
// copvk::Error (InvalidInput) where the bundle has no ground-truth hands or object poses.
std::map<std::string, std::vector<std::vector<double>>> fingertip_gaps(const Bundle& bundle);

struct GapSummary {
  std::size_t frames = 0;    // with gaps
  double mean_m = 0;         // over those frames and their fingertip regions
  double mean_touching = 0;  // fingertip regions per frame within `touching_m`
};

// The frames first_index..last_index of one side's gaps.
GapSummary summarise_gaps(const std::vector<std::vector<double>>& gaps, std::size_t first_index,
                          std::size_t last_index, double touching_m);

}  // namespace copvk::hit
