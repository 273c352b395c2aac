#include "copvk_hand_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "copvk_hand_digits.h"

namespace copvk {
namespace {

using namespace hand_build;

constexpr int kColumns = 16;                 // palm columns across, 4 under each finger
constexpr int kPalmRing = 2 * kColumns + 2;  // palm cross-section: 2 rows and 2 sides
constexpr int kKnuckleRing = 6;              // palm rings 0 (wrist) .. 6 (knuckles)
constexpr int kRimRing = kKnuckleRing + 1;   // the distal cap's rim, the fingers' bases
constexpr std::array<int, 3> kThumbPatchAround = {32, 33, 0};  // radial-palmar corner
constexpr int kThumbPatchFirstRing = 1;                        // the patch spans palm rings 1..4

class MeshBuilder {
 public:
  std::uint32_t add(const Vec3& p, Blend b) {
    points_.push_back(p);
    blends_.push_back(b);
    return std::uint32_t(points_.size() - 1);
  }
  // A quad given counter-clockwise from outside.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangles_.insert(triangles_.end(), {a, b, c, a, c, d});
  }
  // Quads between two rings, each counter-clockwise about the tube's direction (proximal first).
  void strip(const std::vector<std::uint32_t>& proximal, const std::vector<std::uint32_t>& distal) {
    const std::size_t n = proximal.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t next = (i + 1) % n;
      quad(proximal[i], proximal[next], distal[next], distal[i]);
    }
  }
  void fan(const std::vector<std::uint32_t>& ring, std::uint32_t tip) {
    for (std::size_t i = 0; i < ring.size(); ++i)
      triangles_.insert(triangles_.end(), {ring[i], ring[(i + 1) % ring.size()], tip});
  }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<Blend>& blends() const { return blends_; }
  const std::vector<std::uint32_t>& triangles() const { return triangles_; }

 private:
  std::vector<Vec3> points_;
  std::vector<Blend> blends_;
  std::vector<std::uint32_t> triangles_;
};

// Palm cross-sections: `around` runs counter-clockwise about +x from the radial side (column
// 15, row 1) over the back (row 2), the ulnar side (column 0, row 1) and the palm (row 0).
struct GridPoint {
  int column, row;
};

GridPoint grid_point(int around) {
  if (around == 0) return {kColumns - 1, 1};
  if (around <= kColumns) return {kColumns - around, 2};
  if (around == kColumns + 1) return {0, 1};
  return {around - kColumns - 2, 0};
}

int around_index(GridPoint g) {
  if (g.row == 1) return g.column == 0 ? kColumns + 1 : 0;
  if (g.row == 2) return kColumns - g.column;
  return kColumns + 2 + g.column;
}

// The cross-section vertex of a finger's base patch at a palm grid point: column 4p + k, bottom
// row j = 6 + k, top row j = 4 - k, the sides j = 5 (ulnar) and j = 0 (radial).
int patch_vertex(GridPoint g) {
  const int k = g.column % 4;
  if (g.row == 0) return 6 + k;
  if (g.row == 2) return 4 - k;
  return k == 0 ? 5 : 0;
}

Vec3 wrist_point(GridPoint g) {
  constexpr double x = 0.002, centre_y = -0.006, half_width = 0.029, bottom = -0.0145, top = 0.0135;
  if (g.row == 1) return {x, centre_y + (g.column == 0 ? -half_width : half_width), 0};
  const double u = -1 + (2.0 * g.column + 1) / kColumns;
  const double round = std::pow(1 - std::pow(std::abs(u), 5), 0.2);
  return {x, centre_y + 0.96 * half_width * u, round * (g.row == 0 ? bottom : top)};
}

Vec3 knuckle_point(const std::array<DigitSpec, 4>& fingers, GridPoint g) {
  constexpr std::array<double, 4> across = {-0.78, -0.28, 0.28, 0.78};
  constexpr double bottom = -0.0118, top = 0.0108, widen = 0.0012, side_widen = 0.002;
  const DigitSpec& f = fingers[g.column / 4];
  const double s = f.zones[0][0];
  const Vec3 centre = f.origin + s * f.section.col(0);
  const double half_side = half_sizes(f, s)[0] + widen;
  if (g.row == 1) {
    const double sign = g.column == 0 ? -1 : 1;
    return centre + sign * (half_side + side_widen) * f.section.col(1);
  }
  const bool outer = g.column == 0 || g.column == kColumns - 1;
  const double z = (outer ? 0.8 : 1.0) * (g.row == 0 ? bottom : top);
  return centre + across[g.column % 4] * half_side * f.section.col(1) + z * f.section.col(2);
}

// The thenar (under the thumb's base) and hypothenar (ulnar edge) mounds of the palm, as depth
// below the palm at column c and fraction t from the wrist to the knuckles.
double pad_fullness(int column, double t) {
  auto bump = [](double x, double centre, double width) {
    const double u = (x - centre) / width;
    return std::abs(u) < 1 ? 0.5 * (1 + std::cos(std::numbers::pi * u)) : 0.0;
  };
  return 0.0045 * bump(column, 12.5, 4.5) * bump(t, 0.35, 0.4) +
         0.0025 * bump(column, 1.5, 3.5) * bump(t, 0.45, 0.45);
}

// Palm ring i (0 wrist .. 6 knuckles): a loft between the wrist and the knuckles, fuller in the
// middle of the palm.
Vec3 palm_point(const std::array<DigitSpec, 4>& fingers, int ring, GridPoint g) {
  // Closer rings where the thumb's base patch sits (rings 1..4).
  constexpr std::array<double, kKnuckleRing + 1> along = {0, 0.20, 0.32, 0.44, 0.56, 0.78, 1};
  const double t = along[ring];
  Vec3 p = (1 - t) * wrist_point(g) + t * knuckle_point(fingers, g);
  const double fullness = std::sin(std::numbers::pi * t);
  if (g.row == 0) p.z() -= 0.0025 * fullness + pad_fullness(g.column, t);
  if (g.row == 2) p.z() += 0.001 * fullness;
  if (g.row == 1) p.y() += (g.column == 0 ? -0.003 : 0.002) * fullness;
  return p;
}

class HandBuilder {
 public:
  HandBuilder() : fingers_(finger_specs()), thumb_(thumb_spec()) {}

  void build() {
    add_palm_rings();
    add_wrist_cap();
    add_distal_cap();
    for (int p = 0; p < 4; ++p) add_finger(p);
    add_thumb();
    add_palm_regions();
  }

  const MeshBuilder& mesh() const { return mesh_; }
  const std::array<DigitSpec, 4>& fingers() const { return fingers_; }
  const DigitSpec& thumb() const { return thumb_; }
  // Indexed by finger: pinky, ring, middle, index (the palm's column order); then the thumb.
  const std::array<std::vector<std::uint32_t>, 5>& pads() const { return pads_; }
  const std::array<std::uint32_t, 5>& tips() const { return tips_; }
  const std::array<std::vector<std::uint32_t>, 3>& palm_regions() const { return palm_regions_; }

 private:
  bool in_thumb_patch_hole(int ring, int around) const {
    return (ring == kThumbPatchFirstRing + 1 || ring == kThumbPatchFirstRing + 2) &&
           around == kThumbPatchAround[1];
  }
  bool in_thumb_patch_quad(int ring, int around) const {
    return ring >= kThumbPatchFirstRing && ring < kThumbPatchFirstRing + 3 &&
           (around == kThumbPatchAround[0] || around == kThumbPatchAround[1]);
  }

  Vec3 rim_point(GridPoint g) const {
    return digit_point(fingers_[g.column / 4], kCapS, patch_vertex(g));
  }

  void add_palm_rings() {
    for (int ring = 0; ring <= kRimRing; ++ring) {
      palm_[ring].assign(kPalmRing, 0);
      for (int a = 0; a < kPalmRing; ++a) {
        if (in_thumb_patch_hole(ring, a)) continue;
        const GridPoint g = grid_point(a);
        const bool rim = ring == kRimRing;
        const Vec3 p = rim ? rim_point(g) : palm_point(fingers_, ring, g);
        const Blend b = rim ? digit_blend(fingers_[g.column / 4], kCapS) : Blend{};
        palm_[ring][a] = mesh_.add(p, b);
      }
    }
    for (int ring = 0; ring < kRimRing; ++ring)
      for (int a = 0; a < kPalmRing; ++a) {
        if (in_thumb_patch_quad(ring, a)) continue;
        const int next = (a + 1) % kPalmRing;
        mesh_.quad(palm_[ring][a], palm_[ring][next], palm_[ring + 1][next], palm_[ring + 1][a]);
      }
  }

  std::uint32_t palm_vertex(int ring, GridPoint g) const { return palm_[ring][around_index(g)]; }

  // The wrist's cap: a grid over ring 0 whose middle row bulges back past the wrist.
  void add_wrist_cap() {
    std::array<std::uint32_t, kColumns> middle;
    middle[0] = palm_vertex(0, {0, 1});
    middle[kColumns - 1] = palm_vertex(0, {kColumns - 1, 1});
    for (int c = 1; c < kColumns - 1; ++c) {
      const Vec3 bottom = mesh_.points()[palm_vertex(0, {c, 0})];
      const Vec3 top = mesh_.points()[palm_vertex(0, {c, 2})];
      const double u = -1 + (2.0 * c + 1) / kColumns;
      const Vec3 p = 0.5 * (bottom + top) - Vec3(0.007 * (1 - u * u), 0, 0);
      middle[c] = mesh_.add(p, Blend{});
    }
    auto at = [&](int c, int r) { return r == 1 ? middle[c] : palm_vertex(0, {c, r}); };
    for (int c = 0; c + 1 < kColumns; ++c)
      for (int r = 0; r < 2; ++r)
        mesh_.quad(at(c, r), at(c, r + 1), at(c + 1, r + 1), at(c + 1, r));
  }

  // The distal cap: the fingers' base patches, webbed between neighbours.
  void add_distal_cap() {
    for (int c = 0; c < kColumns; ++c) {
      const bool side = c == 0 || c == kColumns - 1;
      if (side || c % 4 == 1 || c % 4 == 2) continue;
      cap_middle_[c] = mesh_.add(rim_point({c, 1}), digit_blend(fingers_[c / 4], kCapS));
    }
    for (int c = 3; c + 1 < kColumns; c += 4)
      for (int r = 0; r < 2; ++r)
        mesh_.quad(cap_vertex({c, r}), cap_vertex({c + 1, r}), cap_vertex({c + 1, r + 1}),
                   cap_vertex({c, r + 1}));
  }

  std::uint32_t cap_vertex(GridPoint g) const {
    const bool side = g.column == 0 || g.column == kColumns - 1;
    return g.row == 1 && !side ? cap_middle_[g.column] : palm_vertex(kRimRing, g);
  }

  std::vector<std::uint32_t> finger_base(int p) const {
    const int c0 = 4 * p;
    std::vector<std::uint32_t> ring(kRing);
    for (int k = 0; k < 4; ++k) {
      ring[patch_vertex({c0 + k, 0})] = cap_vertex({c0 + k, 0});
      ring[patch_vertex({c0 + k, 2})] = cap_vertex({c0 + k, 2});
    }
    ring[5] = cap_vertex({c0, 1});
    ring[0] = cap_vertex({c0 + 3, 1});
    return ring;
  }

  // Rings along the digit from `base` to the tip vertex. The pad: the vertices rigid on the last
  // bone whose offsets from the axis lie most along `pad_direction`, and the tip.
  void add_digit(const DigitSpec& d, std::vector<std::uint32_t> ring, const Vec3& pad_direction,
                 std::vector<std::uint32_t>& pad, std::uint32_t& tip) {
    for (const RingPlace& place : digit_rings(d)) {
      std::vector<std::uint32_t> next(kRing);
      for (int j = 0; j < kRing; ++j)
        next[j] = mesh_.add(digit_point(d, place, j), digit_blend(d, place.s));
      mesh_.strip(ring, next);
      ring = next;
      if (place.s >= d.zones[2][1]) add_pad_vertices(d, ring, place.s, pad_direction, pad);
    }
    tip = mesh_.add(d.origin + d.tip_s * d.section.col(0), digit_blend(d, d.tip_s));
    mesh_.fan(ring, tip);
    pad.push_back(tip);
  }

  void add_pad_vertices(const DigitSpec& d, const std::vector<std::uint32_t>& ring, double s,
                        const Vec3& direction, std::vector<std::uint32_t>& pad) const {
    const Vec3 centre = d.origin + s * d.section.col(0);
    std::array<std::pair<double, std::uint32_t>, kRing> by_alignment;
    for (int j = 0; j < kRing; ++j)
      by_alignment[j] = {-(mesh_.points()[ring[j]] - centre).normalized().dot(direction), ring[j]};
    std::sort(by_alignment.begin(), by_alignment.end());
    for (int k = 0; k < 4; ++k) pad.push_back(by_alignment[k].second);
  }

  void add_finger(int p) {
    add_digit(fingers_[p], finger_base(p), -fingers_[p].axes.col(2), pads_[p], tips_[p]);
  }

  std::vector<std::uint32_t> thumb_base() const {
    // Patch points (u around, v along the palm) counter-clockwise seen from outside, starting
    // at the side the thumb's cross-section calls angle 0.
    constexpr std::array<std::array<int, 2>, kRing> uv = {
        {{1, 0}, {2, 0}, {2, 1}, {2, 2}, {2, 3}, {1, 3}, {0, 3}, {0, 2}, {0, 1}, {0, 0}}};
    std::vector<std::uint32_t> ring;
    for (auto [u, v] : uv) ring.push_back(palm_[kThumbPatchFirstRing + v][kThumbPatchAround[u]]);
    return ring;
  }

  void add_thumb() { add_digit(thumb_, thumb_base(), -thumb_.axes.col(2), pads_[4], tips_[4]); }

  void add_palm_regions() {
    auto add = [&](int region, int first_ring, int last_ring, int first_column, int last_column) {
      for (int ring = first_ring; ring <= last_ring; ++ring)
        for (int c = first_column; c <= last_column; ++c)
          palm_regions_[region].push_back(palm_vertex(ring, {c, 0}));
    };
    add(0, kKnuckleRing - 1, kKnuckleRing, 8, 15);
    add(1, kKnuckleRing - 1, kKnuckleRing, 0, 7);
    add(2, 1, 3, 5, 13);
  }

  MeshBuilder mesh_;
  std::array<DigitSpec, 4> fingers_;
  DigitSpec thumb_;
  std::array<std::vector<std::uint32_t>, kRimRing + 1> palm_;
  std::array<std::uint32_t, kColumns> cap_middle_{};
  std::array<std::vector<std::uint32_t>, 5> pads_;
  std::array<std::uint32_t, 5> tips_{};
  std::array<std::vector<std::uint32_t>, 3> palm_regions_;
};

SkinWeights skin_weights(const Blend& b) {
  SkinWeights w;
  if (b.a == b.b || b.t == 0) {
    w.joint[0] = b.a;
    w.weight[0] = 1;
  } else if (b.t == 1) {
    w.joint[0] = b.b;
    w.weight[0] = 1;
  } else {
    w.joint = {b.a, b.b, 0, 0};
    w.weight = {1 - b.t, b.t, 0, 0};
  }
  return w;
}

void set_joints(const HandBuilder& hand, CopvkHandModel& model) {
  model.parents = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14};
  model.joint_frames[0] = row_major(Mat3::Identity());
  auto set_digit = [&](const DigitSpec& d) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = d.origin + d.joint_s[k] * d.section.col(0);
      model.joint_positions[d.joints[k]] = {p.x(), p.y(), p.z()};
      model.joint_frames[d.joints[k]] = row_major(d.axes);
    }
  };
  for (const DigitSpec& d : hand.fingers()) set_digit(d);
  set_digit(hand.thumb());
}

}  // namespace

std::array<double, 9> row_major(const Eigen::Matrix3d& m) {
  std::array<double, 9> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);
  return out;
}

CopvkHandModel copvk_right_hand_geometry() {
  HandBuilder hand;
  hand.build();
  CopvkHandModel model;
  for (const Vec3& p : hand.mesh().points())
    model.rest_vertices.insert(model.rest_vertices.end(), {p.x(), p.y(), p.z()});
  model.faces = hand.mesh().triangles();
  for (const Blend& b : hand.mesh().blends()) model.skin.push_back(skin_weights(b));
  set_joints(hand, model);
  // Pads are indexed pinky, ring, middle, index, thumb; regions run thumb to pinky.
  constexpr std::array<int, 5> pad_of_region = {4, 3, 2, 1, 0};
  for (int r = 0; r < 5; ++r) {
    model.contact_regions.push_back(hand.pads()[pad_of_region[r]]);
    model.tip_vertices[r] = hand.tips()[pad_of_region[r]];
  }
  for (const auto& region : hand.palm_regions()) model.contact_regions.push_back(region);
  return model;
}

}  // namespace copvk
