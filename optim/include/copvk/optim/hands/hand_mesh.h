#pragma once
#include <cstdint>
#include <vector>

namespace copvk {

// A posed hand, the common output of every hand model: a closed triangle mesh in the hand frame
// with its vertex normals and the vertex groups that take part in contact.
struct HandMesh {
  std::vector<double> vertices;      // V x 3, metres, hand frame
  std::vector<std::uint32_t> faces;  // F x 3, counter-clockwise seen from outside
  std::vector<float> normals;        // V x 3, unit (angle_weighted_normals)
  // Thumb, index, middle, ring and pinky fingertip pads, then the palm areas.
  std::vector<std::vector<std::uint32_t>> contact_regions;
  std::uint32_t fingertip_regions = 5;  // the first regions that are fingertips
};

}  // namespace copvk
