// `copvk grasps`: the paper's stable-grasp extraction on generated bundles, whose timelines are
// known, the contact sets recomputed from the ground truth, and the fingertips' gaps.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "hit/bundle.h"
#include "hit/fingertip_gaps.h"
#include "hit/grasp_timeline.h"
#include "support/files.h"
#include "support/test_context.h"
#include "synth/generator.h"

namespace {

using copvk::hit::SegmentType;

copvk::hit::Bundle generated(const copvk::test::TempDir& tmp, std::uint64_t seed, int frames,
                             const std::string& timeline = "") {
  copvk::synth::SynthOptions o;
  o.output = tmp / "hit";
  o.seed = seed;
  o.frames = frames;
  o.noise = copvk::synth::NoiseLevel::None;
  o.image_scale = 0.5;
  if (!timeline.empty()) o.timeline = timeline;
  copvk::synth::generate_bundle(copvk::test::context(), o, [](std::size_t, std::size_t) {});
  return copvk::hit::load_bundle(tmp / "hit");
}

}  // namespace

TEST_CASE("grasps: eq. 1 finds the generator's stable grasps within a few frames",
          "[grasps][not-sanitized]") {
  for (std::uint64_t seed : {1, 2}) {
    copvk::test::TempDir tmp;
    const auto b = generated(tmp, seed, 48);
    const auto contacts = copvk::hit::ground_truth_contacts(b);
    const auto found = copvk::hit::grasp_timeline(b, contacts, 0.5);
    std::vector<copvk::hit::Segment> stable, truth;
    for (const auto& s : found)
      if (s.type == SegmentType::Stable) stable.push_back(s);
    for (const auto& s : b.segments)
      if (s.type == SegmentType::Stable) truth.push_back(s);
    INFO("seed " << seed);
    REQUIRE(truth.size() == 1);
    REQUIRE(stable.size() == 1);
    CHECK(stable[0].hand == truth[0].hand);
    INFO("found " << stable[0].first << "-" << stable[0].last << ", generated " << truth[0].first
                  << "-" << truth[0].last);
    CHECK(std::abs(stable[0].first - truth[0].first) <= 4);
    CHECK(std::abs(stable[0].last - truth[0].last) <= 4);
    // Static where no hand touches: the timeline starts and ends static, as generated.
    CHECK(found.front().type == SegmentType::Static);
    CHECK(found.back().type == SegmentType::Static);
  }
}

TEST_CASE("grasps: contact sets recomputed from ground-truth vertices match the stored ones",
          "[grasps]") {
  copvk::test::TempDir tmp;
  auto b = generated(tmp, 4, 40);
  const auto stored = copvk::hit::ground_truth_contacts(b);
  for (auto& [side, hand] : b.ground_truth->hands) hand.contacts.clear();
  const auto recomputed = copvk::hit::ground_truth_contacts(b);
  REQUIRE(recomputed.size() == stored.size());
  std::size_t non_empty = 0;
  for (const auto& [side, sets] : stored) {
    const auto& again = recomputed.at(side);
    REQUIRE(again.size() == sets.size());
    for (std::size_t t = 0; t < sets.size(); ++t) {
      INFO(side << " frame " << t);
      if (sets[t].empty()) {
        CHECK(again[t].size() <= 2);  // float rounding at exactly 1 cm at most
        continue;
      }
      ++non_empty;
      CHECK(copvk::contact_iou(sets[t], again[t]) > 0.95);
    }
  }
  CHECK(non_empty > 10);
}

TEST_CASE("grasps: a bundle without ground-truth hands is a clear error", "[grasps]") {
  copvk::hit::Bundle b;
  b.directory = "somewhere";
  CHECK_THAT(copvk::test::error_message([&] { copvk::hit::ground_truth_contacts(b); }),
             Catch::Contains("somewhere: the bundle has no ground-truth hands"));
}

TEST_CASE("grasps: fingertip gaps agree with the contact sets' 1 cm rule", "[grasps]") {
  copvk::test::TempDir tmp;
  const auto b = generated(tmp, 4, 40);
  const auto contacts = copvk::hit::ground_truth_contacts(b);
  const auto gaps = copvk::hit::fingertip_gaps(b);
  REQUIRE_FALSE(gaps.empty());
  std::size_t touching = 0, far = 0;
  for (const auto& [side, per_frame] : gaps) {
    const auto& topology = b.hands.at(side).topology;
    REQUIRE(per_frame.size() == b.frames.size());
    for (std::size_t t = 0; t < per_frame.size(); ++t) {
      REQUIRE(per_frame[t].size() == topology.fingertip_regions);
      const auto& in_contact = contacts.at(side)[t];
      for (std::size_t r = 0; r < per_frame[t].size(); ++r) {
        const double gap = per_frame[t][r];
        const auto& region = topology.contact_regions[r];
        const bool any = std::any_of(region.begin(), region.end(), [&](std::uint32_t v) {
          return std::binary_search(in_contact.begin(), in_contact.end(), v);
        });
        INFO(side << " frame " << t << " fingertip " << r << ": gap " << gap << " m");
        CHECK(gap >= 0);
        if (std::abs(gap - copvk::kContactDistance) > 1e-6) CHECK(any == (gap <= 0.01));
        touching += gap <= 0.005;
        far += gap > 0.05;
      }
    }
  }
  // The generated hand both grasps the object and idles away from it.
  CHECK(touching > 10);
  CHECK(far > 10);
}

TEST_CASE("grasps: fingertip gaps summarised over a segment's frames", "[grasps]") {
  const std::vector<std::vector<double>> gaps = {{0.5}, {0.0, 0.02}, {}, {0.004, 0.01}, {0.3}};
  const auto s = copvk::hit::summarise_gaps(gaps, 1, 3, 0.005);
  CHECK(s.frames == 2);  // frame 2 has no gaps
  CHECK(s.mean_m == Approx((0.0 + 0.02 + 0.004 + 0.01) / 4));
  CHECK(s.mean_touching == Approx(1.0));  // 0 and 0.004 over two frames
  CHECK(copvk::hit::summarise_gaps(gaps, 2, 2, 0.005).frames == 0);
}

TEST_CASE("grasps: fingertip gaps without ground-truth hands or poses are a clear error",
          "[grasps]") {
  copvk::hit::Bundle b;
  b.directory = "somewhere";
  CHECK_THAT(copvk::test::error_message([&] { copvk::hit::fingertip_gaps(b); }),
             Catch::Contains("somewhere: the bundle has no ground-truth hands"));
  b.ground_truth.emplace();
  b.ground_truth->hands["left"] = {};
  CHECK_THAT(copvk::test::error_message([&] { copvk::hit::fingertip_gaps(b); }),
             Catch::Contains("somewhere: fingertip gaps need ground_truth.T_world_from_object"));
}
