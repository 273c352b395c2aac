#pragma once
// The digits of copvk's own hand while it is built (copvk_hand_geometry.cpp): each finger's and
// the thumb's rest frame, joints, cross-section profile and skin blend along its length.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace copvk::hand_build {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr std::uint32_t kWrist = 0;
constexpr int kRing = 10;         // vertices of a digit's cross-section
constexpr double kCapS = -0.003;  // a finger's base, from its MCP

// A vertex's skin while building: (1 - t) on joint a, t on joint b.
struct Blend {
  std::uint32_t a = kWrist, b = kWrist;
  double t = 0;
};

// A cross-section's half-sizes at distance s along a digit (piecewise linear between stations).
struct Station {
  double s, half_side, half_up;
};

struct DigitSpec {
  std::array<std::uint32_t, 3> joints;  // proximal to distal
  Vec3 origin;                          // the first joint's rest position
  Mat3 axes;                            // anatomical rest frame, shared by the digit's joints
  Mat3 section;                         // columns: along the digit, side, up
  std::array<double, 3> joint_s;        // the joints' distances from the first one
  std::array<std::array<double, 2>, 3> zones;  // where each joint's weight ramps from 0 to 1
  std::vector<Station> profile;
  std::vector<double> ring_s;  // rings from the base to the dome's start
  double tip_s;
};

// A ring across a digit at distance s along it: the cross-section at `section_s`, scaled.
struct RingPlace {
  double s, section_s, scale;
};

// Pinky, ring, middle, index: the order of the palm's columns (+y).
std::array<DigitSpec, 4> finger_specs();
DigitSpec thumb_spec();

std::array<double, 2> half_sizes(const DigitSpec& d, double s);
Vec3 digit_point(const DigitSpec& d, RingPlace place, int j);
Vec3 digit_point(const DigitSpec& d, double s, int j);
// The rings from the base to the tip: ring_s, then a dome of two rings.
std::vector<RingPlace> digit_rings(const DigitSpec& d);
Blend digit_blend(const DigitSpec& d, double s);

}  // namespace copvk::hand_build
