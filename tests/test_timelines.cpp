// The published timeline files' quirks and the rules that read them (docs/format.md,
// "Published timelines"): each rule on a small file, then the real EPIC-HIT and HOT3D-HIT files.
#include <catch2/catch.hpp>

#include <map>

#include "hit/published_timelines.h"
#include "shared_data.h"
#include "support/files.h"

using namespace copvk;
using Catch::Matchers::Contains;
using test::error_message;
using test::TempDir;

namespace {

std::vector<hit::PublishedTimeline> read(const std::string& segments,
                                         hit::TimelineAdjustments* adj = nullptr) {
  TempDir dir;
  dir.write("t.json", R"([{"timeline_name": "t", "cat": "mug", "total_start": 0, "total_end": 99,
                           "segments": )" +
                          segments + "}]");
  return hit::read_published_timelines(dir / "t.json", adj);
}

}  // namespace

TEST_CASE("timelines: types, inclusive ranges and shared boundaries pass through", "[hit]") {
  hit::TimelineAdjustments adj;
  const auto t = read(R"([{"st": 0, "ed": 10, "side": null, "ref": "scene_static"},
                          {"st": 10, "ed": 20, "side": "left", "ref": "scene_dynamic"},
                          {"st": 20, "ed": 40, "side": "left", "ref": "inhand"}])",
                      &adj);
  REQUIRE(t.size() == 1);
  CHECK(t[0].name == "t");
  CHECK(t[0].category == "mug");
  REQUIRE(t[0].segments.size() == 3);
  CHECK(t[0].segments[0].type == hit::SegmentType::Static);
  CHECK_FALSE(t[0].segments[0].hand);
  CHECK(t[0].segments[1].type == hit::SegmentType::Unstable);
  CHECK(t[0].segments[2].type == hit::SegmentType::Stable);
  CHECK(t[0].segments[2].hand == "left");
  CHECK(t[0].segments[2].first == 20);
  CHECK(t[0].segments[2].last == 40);
  CHECK(adj.overlaps_trimmed + adj.inverted_dropped + adj.contained_dropped + adj.gaps == 0);
}

TEST_CASE("timelines: each quirk has its rule", "[hit]") {
  SECTION("an inverted segment is dropped") {
    hit::TimelineAdjustments adj;
    const auto t = read(R"([{"st": 50, "ed": 2, "side": null, "ref": "scene_dynamic"},
                            {"st": 2, "ed": 60, "side": "right", "ref": "inhand"}])",
                        &adj);
    REQUIRE(t[0].segments.size() == 1);
    CHECK(t[0].segments[0].first == 2);
    CHECK(adj.inverted_dropped == 1);
  }
  SECTION("an overlap starts the later segment on the earlier one's last frame") {
    hit::TimelineAdjustments adj;
    const auto t = read(R"([{"st": 0, "ed": 30, "side": "left", "ref": "inhand"},
                            {"st": 28, "ed": 50, "side": null, "ref": "scene_static"}])",
                        &adj);
    REQUIRE(t[0].segments.size() == 2);
    CHECK(t[0].segments[1].first == 30);
    CHECK(adj.overlaps_trimmed == 1);
  }
  SECTION("a grasp inside another (the other hand, briefly) is dropped") {
    hit::TimelineAdjustments adj;
    const auto t = read(R"([{"st": 0, "ed": 50, "side": "right", "ref": "inhand"},
                            {"st": 20, "ed": 30, "side": "left", "ref": "inhand"},
                            {"st": 50, "ed": 60, "side": null, "ref": "scene_static"}])",
                        &adj);
    REQUIRE(t[0].segments.size() == 2);
    CHECK(t[0].segments[0].hand == "right");
    CHECK(adj.contained_dropped == 1);
  }
  SECTION("segments out of order are sorted; gaps are counted and kept") {
    hit::TimelineAdjustments adj;
    const auto t = read(R"([{"st": 40, "ed": 60, "side": null, "ref": "scene_static"},
                            {"st": 0, "ed": 30, "side": "left", "ref": "inhand"}])",
                        &adj);
    REQUIRE(t[0].segments.size() == 2);
    CHECK(t[0].segments[0].first == 0);
    CHECK(t[0].segments[1].first == 40);
    CHECK(adj.gaps == 1);
  }
  SECTION("a hand segment without a side takes the next grasp's, else the previous one's") {
    hit::TimelineAdjustments adj;
    const auto t = read(R"([{"st": 0, "ed": 10, "side": null, "ref": "scene_static"},
                            {"st": 10, "ed": 15, "side": null, "ref": "scene_dynamic"},
                            {"st": 15, "ed": 30, "side": "right", "ref": "inhand"},
                            {"st": 30, "ed": 35, "side": null, "ref": "scene_dynamic"},
                            {"st": 35, "ed": 50, "side": null, "ref": "scene_static"},
                            {"st": 50, "ed": 55, "side": null, "ref": "scene_dynamic"},
                            {"st": 55, "ed": 60, "side": null, "ref": "scene_static"}])",
                        &adj);
    const auto& s = t[0].segments;
    REQUIRE(s.size() == 7);
    CHECK(s[1].hand == "right");
    CHECK(s[1].hand_inferred);
    CHECK(s[3].hand == "right");
    CHECK_FALSE(s[5].hand);
    CHECK(adj.hands_inferred == 2);
    CHECK(adj.hands_unknown == 1);
  }
}

TEST_CASE("timelines: malformed files are named", "[hit][errors]") {
  TempDir dir;
  dir.write("a.json", "{}");
  CHECK_THAT(error_message([&] { hit::read_published_timelines(dir / "a.json"); }),
             Contains("a.json") && Contains("expected a list of timelines"));
  CHECK_THAT(error_message([&] { read(R"([{"st": 0, "ed": 1, "side": null, "ref": "static"}])"); }),
             Contains("[0].segments[0].ref: expected scene_static, scene_dynamic or inhand"));
  CHECK_THAT(
      error_message([&] { read(R"([{"st": 0, "ed": 1, "side": "both", "ref": "inhand"}])"); }),
      Contains("[0].segments[0].side: expected \"left\", \"right\" or null"));
  CHECK_THAT(
      error_message([&] { read(R"([{"st": "a", "ed": 1, "side": null, "ref": "inhand"}])"); }),
      Contains("[0].segments[0].st: expected an integer"));
}

TEST_CASE("timelines: the published EPIC-HIT and HOT3D-HIT files", "[data]") {
  if (!shared_data_available()) return;
  hit::TimelineAdjustments adj;
  const auto epic = hit::read_published_timelines(kSharedData / "timelines/epic_hit.json", &adj);
  std::map<hit::SegmentType, int> counts;
  for (const auto& t : epic)
    for (const auto& s : t.segments) ++counts[s.type];
  CHECK(epic.size() == 96);
  CHECK(counts[hit::SegmentType::Static] == 135);
  CHECK(counts[hit::SegmentType::Unstable] == 28);
  CHECK(counts[hit::SegmentType::Stable] == 106);
  // EPIC-HIT's quirks: 8 boundaries overlapping by 1-2 frames, 53 gaps, sides always given.
  CHECK(adj.overlaps_trimmed == 8);
  CHECK(adj.gaps == 53);
  CHECK(adj.inverted_dropped + adj.contained_dropped + adj.hands_inferred + adj.hands_unknown == 0);

  const auto hot3d = hit::read_published_timelines(kSharedData / "timelines/hot3d_hit.json", &adj);
  CHECK(hot3d.size() == 113);
  std::size_t segments = 0;
  for (const auto& t : hot3d) {
    segments += t.segments.size();
    for (std::size_t i = 1; i < t.segments.size(); ++i)
      REQUIRE(t.segments[i].first >= t.segments[i - 1].last);  // ordered, boundaries shared
    for (const auto& s : t.segments) REQUIRE(s.first <= s.last);
  }
  // 3,288 in the file: 18 inverted first segments and 189 grasps inside another dropped.
  CHECK(adj.inverted_dropped == 18);
  CHECK(adj.contained_dropped == 189);
  CHECK(segments == 3288 - 18 - 189);
  CHECK(adj.overlaps_trimmed == 62);
  CHECK(adj.hands_inferred == 891);
  CHECK(adj.hands_unknown == 273);
}
