#pragma once
// Whether a mesh maps onto itself when turned about its vertical axis (z, through the centre of
// its xy bounding box): continuously (a surface of revolution: bottle, bowl, glass, plate), by
// a half turn only, or not at all (a mug's handle). For the BOP-style symmetries a bundle
// declares, so that ADD does not count a turn the images cannot show.
#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace copvk {

enum class VerticalSymmetry { None, HalfTurn, Continuous };

struct DetectedSymmetry {
  VerticalSymmetry kind = VerticalSymmetry::None;
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  // on the axis, z = 0
};

// A turn counts when every turned vertex lies within `tolerance` x the mesh's bounding-box
// diagonal of the surface; continuous symmetry is tested at turns of 7, 31, 90 and 163 degrees.
DetectedSymmetry detect_vertical_symmetry(std::span<const double> vertices,
                                          std::span<const std::uint32_t> faces,
                                          double tolerance = 0.02);

}  // namespace copvk
