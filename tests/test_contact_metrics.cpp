// Contact sets, their IoU, SCA and the stable-grasp extraction (docs/method.md, "Metrics",
// eq. 1).
#include <catch2/catch.hpp>
#include <random>

#include "copvk/optim/metrics/contact_metrics.h"
#include "support/scenes.h"

namespace {

using copvk::ContactSet;
using copvk::FrameRange;

// Eq. 1 straight from the definition: every window of every run, every pair checked.
std::vector<FrameRange> brute_force(const std::vector<ContactSet>& sets, double tau) {
  std::vector<FrameRange> out;
  std::size_t t = 0;
  while (t < sets.size()) {
    if (sets[t].empty()) {
      ++t;
      continue;
    }
    std::size_t end = t;
    while (end + 1 < sets.size() && !sets[end + 1].empty()) ++end;
    FrameRange best{t, t};
    for (std::size_t l = t; l <= end; ++l)
      for (std::size_t r = l; r <= end; ++r) {
        bool ok = true;
        for (std::size_t i = l; i <= r && ok; ++i)
          for (std::size_t j = i + 1; j <= r && ok; ++j)
            ok = copvk::contact_iou(sets[i], sets[j]) > tau;
        if (ok && r - l > best.last - best.first) best = {l, r};
      }
    out.push_back(best);
    t = end + 1;
  }
  return out;
}

}  // namespace

TEST_CASE("contact IoU and SCA by hand", "[metrics]") {
  const ContactSet a = {1, 2, 3}, b = {2, 3, 4}, c = {7, 8}, empty;
  CHECK(copvk::contact_iou(a, b) == Approx(0.5));
  CHECK(copvk::contact_iou(a, a) == 1);
  CHECK(copvk::contact_iou(a, c) == 0);
  CHECK(copvk::contact_iou(a, empty) == 0);
  CHECK(copvk::contact_iou(empty, empty) == 0);  // an empty set's row and column are zero
  const std::vector<ContactSet> same = {a, a, a, a};
  CHECK(copvk::stable_contact_agreement(same) == 1);
  const std::vector<ContactSet> disjoint = {{1}, {2}, {3}, {4}};
  CHECK(copvk::stable_contact_agreement(disjoint) == Approx(4.0 / 16));  // the diagonal only
  const std::vector<ContactSet> none = {empty, empty};
  CHECK(copvk::stable_contact_agreement(none) == 0);
  const std::vector<ContactSet> one_empty = {a, a, empty, a};
  CHECK(copvk::stable_contact_agreement(one_empty) == Approx(9.0 / 16));
  const std::vector<ContactSet> mixed = {a, b};
  CHECK(copvk::stable_contact_agreement(mixed) == Approx((1 + 1 + 0.5 + 0.5) / 4));
}

TEST_CASE("contact sets: vertices within 1 cm of a sphere or inside it", "[metrics]") {
  const auto sphere = copvk::test::icosphere(3, 0.05f);
  const std::vector<double> v(sphere.vertices.begin(), sphere.vertices.end());
  const copvk::MeshDistance object(v, sphere.faces);
  // Radii 0 (centre: deep inside), 0.03, 0.055 (5 mm out), 0.059, 0.061 (11 mm out), 0.2.
  const std::vector<double> hand = {0, 0, 0,     0.03,  0, 0, 0, 0.055, 0,
                                    0, 0, 0.059, 0.061, 0, 0, 0, 0.2,   0};
  CHECK(copvk::contact_set(object, hand) == ContactSet{0, 1, 2, 3});
}

TEST_CASE("stable grasps: eq. 1 by the sweep equals brute force", "[metrics]") {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> coin(0, 9);
  for (int trial = 0; trial < 200; ++trial) {
    // A drifting contact set: vertices join and leave a few at a time, with gaps of no contact.
    std::vector<ContactSet> sets;
    std::vector<std::uint32_t> current = {1, 2, 3, 4, 5, 6};
    const int frames = 5 + trial % 40;
    for (int t = 0; t < frames; ++t) {
      if (coin(rng) == 0) {
        sets.push_back({});
        continue;
      }
      std::vector<std::uint32_t> next;
      for (auto x : current)
        if (coin(rng) > 1) next.push_back(x);
      for (int k = 0; k < 2; ++k)
        if (coin(rng) > 4) next.push_back(std::uint32_t(coin(rng) + 10 * (t % 3)));
      if (next.empty()) next.push_back(std::uint32_t(coin(rng)));
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      sets.push_back(next);
      current = next;
    }
    for (double tau : {0.3, 0.5, 0.7}) {
      INFO("trial " << trial << " tau " << tau);
      REQUIRE(copvk::stable_grasps(sets, tau) == brute_force(sets, tau));
    }
  }
}

TEST_CASE("stable grasps: a constant grasp between changing contacts is found exactly",
          "[metrics]") {
  std::vector<ContactSet> sets(3);                                   // no contact
  for (std::uint32_t t = 0; t < 5; ++t) sets.push_back({t, t + 1});  // contacts changing
  for (int t = 0; t < 20; ++t) sets.push_back({20, 21, 22, 23});     // held
  for (std::uint32_t t = 0; t < 4; ++t) sets.push_back({30 + t});    // changing again
  sets.push_back({});
  const auto found = copvk::stable_grasps(sets, 0.5);
  REQUIRE(found.size() == 1);
  CHECK(found[0] == FrameRange{8, 27});
  CHECK(copvk::stable_grasps(std::vector<ContactSet>(4), 0.5).empty());
}
