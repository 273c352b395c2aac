#include "copvk_hand_digits.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace copvk::hand_build {
namespace {

Mat3 rotation_z(double angle) { return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix(); }

struct FingerShape {
  std::uint32_t first_joint;
  Vec3 mcp;
  double spread;                  // rest direction's angle from +x toward +y
  std::array<double, 3> lengths;  // MCP-PIP, PIP-DIP, DIP-tip
  double width, height;           // at the base
  std::array<double, 3> blend;    // half-widths of the MCP, PIP and DIP zones
};

std::array<FingerShape, 4> finger_shapes() {
  return {{
      {7,
       {0.0810, -0.0435, 0},
       -0.24,
       {0.031, 0.019, 0.019},
       0.0165,
       0.0155,
       {0.010, 0.0095, 0.0065}},
      {10,
       {0.0915, -0.0225, 0},
       -0.12,
       {0.040, 0.026, 0.021},
       0.0185,
       0.0175,
       {0.011, 0.012, 0.0075}},
      {4, {0.095, 0, 0}, 0.0, {0.044, 0.027, 0.0205}, 0.0200, 0.0185, {0.011, 0.012, 0.0075}},
      {1, {0.0915, 0.0225, 0}, 0.12, {0.040, 0.024, 0.020}, 0.0195, 0.0180, {0.011, 0.012, 0.0075}},
  }};
}

std::vector<Station> finger_profile(const FingerShape& f) {
  const double a = f.width / 2, b = f.height / 2;
  const double pip = f.lengths[0], dip = pip + f.lengths[1], tip = dip + f.lengths[2];
  return {{kCapS, a, b},
          {pip, 0.92 * a, 0.90 * b},
          {dip, 0.85 * a, 0.80 * b},
          {tip, 0.80 * a, 0.74 * b}};
}

DigitSpec finger_spec(const FingerShape& f) {
  DigitSpec d;
  d.joints = {f.first_joint, f.first_joint + 1, f.first_joint + 2};
  d.origin = f.mcp;
  d.axes = rotation_z(f.spread);
  d.section = d.axes;
  const double pip = f.lengths[0], dip = pip + f.lengths[1];
  d.joint_s = {0, pip, dip};
  for (int k = 0; k < 3; ++k) d.zones[k] = {d.joint_s[k] - f.blend[k], d.joint_s[k] + f.blend[k]};
  d.profile = finger_profile(f);
  d.tip_s = dip + f.lengths[2];
  const double dome_start = d.tip_s - 1.15 * d.profile.back().half_up;
  d.ring_s = {0.004, f.blend[0],       pip - f.blend[1], pip, pip + f.blend[1], dip - f.blend[2],
              dip,   dip + f.blend[2], dome_start};
  return d;
}

// The metacarpal's direction; the phalanges turn forward from it at rest (bend_thumb_at_rest).
Vec3 thumb_direction() { return Vec3(0.5, 0.8, -0.3).normalized(); }

// Columns: along the thumb, its flexion axis, its abduction axis. Flexion turns the thumb toward
// its pad, which faces the palm and the index finger.
Mat3 thumb_axes() {
  const Vec3 x = thumb_direction();
  const Vec3 pad_hint(0, -1, -0.3);
  const Vec3 pad = (pad_hint - pad_hint.dot(x) * x).normalized();
  const Vec3 z = -pad;
  Mat3 m;
  m << x, z.cross(x), z;
  return m;
}

// The cross-section's side axis points back toward the wrist, matching the order of the thumb's
// base patch on the palm.
Mat3 thumb_section() {
  const Vec3 x = thumb_direction();
  const Vec3 back = -Vec3::UnitX();
  const Vec3 side = (back - back.dot(x) * x).normalized();
  Mat3 m;
  m << x, side, x.cross(side);
  return m;
}

}  // namespace

std::array<DigitSpec, 4> finger_specs() {
  const auto shapes = finger_shapes();
  std::array<DigitSpec, 4> specs;
  for (int p = 0; p < 4; ++p) specs[p] = finger_spec(shapes[p]);
  return specs;
}

DigitSpec thumb_spec() {
  DigitSpec d;
  d.joints = {13, 14, 15};
  d.origin = Vec3(0.020, 0.022, -0.010);
  d.axes = thumb_axes();
  d.section = thumb_section();
  d.joint_s = {0, 0.044, 0.075};
  d.zones = {{{0.008, 0.036}, {0.036, 0.052}, {0.0675, 0.0825}}};
  d.profile = {{0.022, 0.0135, 0.0115},
               {0.036, 0.0115, 0.0100},
               {0.044, 0.0112, 0.0098},
               {0.075, 0.0098, 0.0082},
               {0.101, 0.0090, 0.0072}};
  d.tip_s = 0.101;
  d.ring_s = {0.022, 0.036, 0.044, 0.052, 0.0675, 0.075, 0.0825, 0.091};
  return d;
}

std::array<double, 2> half_sizes(const DigitSpec& d, double s) {
  const auto& p = d.profile;
  if (s <= p.front().s) return {p.front().half_side, p.front().half_up};
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (s > p[k].s) continue;
    const double t = (s - p[k - 1].s) / (p[k].s - p[k - 1].s);
    return {std::lerp(p[k - 1].half_side, p[k].half_side, t),
            std::lerp(p[k - 1].half_up, p[k].half_up, t)};
  }
  return {p.back().half_side, p.back().half_up};
}

Vec3 digit_point(const DigitSpec& d, RingPlace place, int j) {
  const double angle = 2 * std::numbers::pi * j / kRing;
  const auto [a, b] = half_sizes(d, place.section_s);
  return d.origin + place.s * d.section.col(0) +
         place.scale *
             (a * std::cos(angle) * d.section.col(1) + b * std::sin(angle) * d.section.col(2));
}

Vec3 digit_point(const DigitSpec& d, double s, int j) { return digit_point(d, {s, s, 1.0}, j); }

std::vector<RingPlace> digit_rings(const DigitSpec& d) {
  std::vector<RingPlace> rings;
  for (double s : d.ring_s) rings.push_back({s, s, 1.0});
  const double dome_start = d.ring_s.back(), dome = d.tip_s - dome_start;
  for (double angle : {std::numbers::pi / 6, std::numbers::pi / 3})
    rings.push_back({dome_start + dome * std::sin(angle), dome_start, std::cos(angle)});
  return rings;
}

Blend digit_blend(const DigitSpec& d, double s) {
  std::uint32_t previous = kWrist;
  for (int k = 0; k < 3; ++k) {
    const auto [lo, hi] = d.zones[k];
    if (s <= lo) return {previous, previous, 0};
    if (s < hi) return {previous, d.joints[k], (s - lo) / (hi - lo)};
    previous = d.joints[k];
  }
  return {previous, previous, 0};
}

}  // namespace copvk::hand_build
