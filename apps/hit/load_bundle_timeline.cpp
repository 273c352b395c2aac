#include "hit/bundle_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include "copvk/engine/error.h"
#include "hit/hand_topology.h"
#include "io/image_io.h"
#include "io/input_file.h"
#include "io/npy.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

namespace fs = std::filesystem;
using nlohmann::json;

void BundleLoader::read_segments(const json& doc) {
  const json* segments = f.member(doc, "segments", "", true);
  if (!segments) return;
  if (!segments->is_array() || segments->empty()) {
    f.problem("segments", "expected a non-empty array of segments, got " + describe(*segments));
    return;
  }
  bool any_static = false;
  for (std::size_t i = 0; i < segments->size(); ++i) {
    const std::string at = index_path("segments", i);
    const json& e = (*segments)[i];
    if (!e.is_object()) {
      f.problem(at, "expected {\"type\", \"first\", \"last\", \"hand\"}, got " + describe(e));
      continue;
    }
    f.unknown_members(e, at, {"type", "first", "last", "hand"}, bundle.warnings);
    Segment s;
    const std::size_t before = problems.size();
    if (auto type = f.string(e, "type", at)) {
      if (*type == "static")
        s.type = SegmentType::Static;
      else if (*type == "unstable")
        s.type = SegmentType::Unstable;
      else if (*type == "stable")
        s.type = SegmentType::Stable;
      else
        f.problem(at + ".type",
                  "expected \"static\", \"unstable\" or \"stable\", got \"" + *type + "\"");
    }
    const auto first = f.integer(e, "first", at), last = f.integer(e, "last", at);
    if (first && last && *first > *last)
      f.problem(at, "first " + std::to_string(*first) + " is after last " + std::to_string(*last));
    for (auto [value, key] : {std::pair{first, "first"}, std::pair{last, "last"}})
      if (value && !frame_index(*value))
        f.problem(at + "." + key, "frame " + std::to_string(*value) + " is not in frames");
    const json* hand = f.member(e, "hand", at, false);
    if (hand && !hand->is_null()) {
      if (!hand->is_string() || (*hand != "left" && *hand != "right"))
        f.problem(at + ".hand", "expected \"left\", \"right\" or null, got " + describe(*hand));
      else
        s.hand = hand->get<std::string>();
    }
    if (problems.size() != before) continue;
    s.first = *first;
    s.last = *last;
    s.first_index = *frame_index(*first);
    s.last_index = *frame_index(*last);
    if (s.type == SegmentType::Static && s.hand)
      f.problem(at + ".hand", "a static segment has no hand; expected null");
    if (s.type != SegmentType::Static) {
      if (!s.hand)
        f.problem(at + ".hand", std::string("a ") + segment_type_name(s.type) +
                                    " segment needs its hand, \"left\" or \"right\"");
      else if (!bundle.hands.count(*s.hand) && !hands_named_but_broken(doc, *s.hand))
        f.problem(at + ".hand", "names the " + *s.hand + " hand, which hands does not have");
    }
    if (!bundle.segments.empty()) {
      const Segment& p = bundle.segments.back();
      if (s.first < p.last)
        f.problem(at, "starts at frame " + std::to_string(s.first) +
                          ", before the previous segment ends (" + std::to_string(p.last) +
                          "); segments are ordered and may share only a boundary frame");
      else if (s.first > p.last && s.first_index > p.last_index + 1)
        bundle.warnings.push_back(f.file().string() + ": " + at + ": frames " +
                                  std::to_string(bundle.frames[p.last_index + 1].number) + "-" +
                                  std::to_string(bundle.frames[s.first_index - 1].number) +
                                  " belong to no segment");
    }
    any_static = any_static || s.type == SegmentType::Static;
    check_segment_frames(s, at);
    bundle.segments.push_back(s);
  }
  if (any_static) {
    std::vector<std::int64_t> missing;
    for (const Frame& fr : bundle.frames)
      if (!fr.T_world_from_camera) missing.push_back(fr.number);
    if (!missing.empty())
      f.problem("frames",
                "the timeline has static segments, so every frame needs "
                "T_world_from_camera; " +
                    std::to_string(missing.size()) + " lack it, first frame " +
                    std::to_string(missing.front()));
  }
}

bool BundleLoader::hands_named_but_broken(const json& doc, const std::string& side) {
  const auto h = doc.find("hands");
  return h != doc.end() && h->is_object() && h->contains(side);
}

void BundleLoader::check_segment_frames(const Segment& s, const std::string& at) {
  const HandTrack* hand =
      s.hand && bundle.hands.count(*s.hand) ? &bundle.hands.at(*s.hand) : nullptr;
  if (s.type != SegmentType::Static && !hand) return;  // reported elsewhere
  for (std::size_t i = s.first_index; i <= s.last_index; ++i)
    if (!mask_known[i]) return;  // that mask's problem is reported already
  for (std::size_t i = s.first_index; i <= s.last_index; ++i)
    if (bundle.frames[i].object_visible && (!hand || hand->T_camera_from_hand[i])) return;
  f.problem(at, std::string("no frame of this ") + segment_type_name(s.type) + " segment has " +
                    (hand ? "both a non-empty object mask and a detected " + *s.hand + " hand"
                          : std::string("a non-empty object mask")));
}

void BundleLoader::read_ground_truth(const json& doc) {
  const json* gt = f.member(doc, "ground_truth", "", false);
  if (!gt) return;
  if (!gt->is_object()) {
    f.problem("ground_truth", "expected an object, got " + describe(*gt));
    return;
  }
  f.unknown_members(*gt, "ground_truth",
                    {"T_world_from_object", "T_world_from_camera", "object_mesh", "hands"},
                    bundle.warnings);
  GroundTruth g;
  const auto read_poses = [&](const std::string& key, std::vector<std::optional<Matrix4>>& to) {
    if (auto file = named_file(*gt, key, "ground_truth", false))
      if (auto a = frame_array(*file, "ground_truth." + key, {4, 4}, "(F, 4, 4)"))
        if (auto poses = transforms(*a, *file)) to = std::move(*poses);
  };
  read_poses("T_world_from_object", g.T_world_from_object);
  read_poses("T_world_from_camera", g.T_world_from_camera);
  if (const json* hands = f.member(*gt, "hands", "ground_truth", false))
    read_ground_truth_hands(*hands, g);
  if (auto mesh = named_file(*gt, "object_mesh", "ground_truth", false)) {
    try {
      io::load_mesh(*mesh, &bundle.warnings);
      g.object_mesh = *mesh;
    } catch (const Error& e) {
      f.problem("ground_truth.object_mesh", e.what());
    }
  }
  bundle.ground_truth = std::move(g);
}

void BundleLoader::read_ground_truth_hands(const json& hands, GroundTruth& g) {
  if (!hands.is_object()) {
    f.problem("ground_truth.hands",
              "expected {\"left\": ..., \"right\": ...}, got " + describe(hands));
    return;
  }
  for (const auto& [side, h] : hands.items()) {
    const std::string at = "ground_truth.hands." + side;
    if (side != "left" && side != "right") {
      f.problem(at, "expected the side \"left\" or \"right\"");
      continue;
    }
    if (!h.is_object()) {
      f.problem(at, "expected {\"vertices\", \"contacts\"}, got " + describe(h));
      continue;
    }
    f.unknown_members(h, at, {"vertices", "contacts"}, bundle.warnings);
    const auto vert_file = named_file(h, "vertices", at, true);
    if (!vert_file) continue;
    const auto vertices = frame_array(*vert_file, at + ".vertices", {0, 3}, "(F, V, 3)");
    if (!vertices) continue;
    GroundTruthHand hand;
    hand.vertex_count = vertices->shape[1];
    const auto track = bundle.hands.find(side);
    if (track != bundle.hands.end() && track->second.vertex_count != hand.vertex_count) {
      problems.add(*vert_file, "",
                   "has " + std::to_string(hand.vertex_count) + " vertices per frame; hands." +
                       side + " has " + std::to_string(track->second.vertex_count));
      continue;
    }
    bool finite = true;
    for (double v : vertices->values) finite = finite && std::isfinite(v);
    if (!finite) {
      problems.add(*vert_file, "", "expected finite ground-truth hand vertices");
      continue;
    }
    hand.vertices.assign(vertices->values.begin(), vertices->values.end());
    if (auto file = named_file(h, "contacts", at, false)) {
      auto contacts = read_contacts(*file, hand.vertex_count);
      if (!contacts) continue;
      hand.contacts = std::move(*contacts);
    }
    g.hands[side] = std::move(hand);
  }
}

std::optional<std::vector<std::vector<std::uint32_t>>> BundleLoader::read_contacts(
    const fs::path& file, std::size_t vertex_count) {
  json doc;
  try {
    doc = read_json_file(file, "contact file");
  } catch (const Error& e) {
    problems.add(file, "", e.what());
    return std::nullopt;
  }
  const json* frames = doc.is_object() && doc.contains("frames") ? &doc["frames"] : nullptr;
  if (!frames || !frames->is_array() || frames->size() != frame_count()) {
    problems.add(file, "frames",
                 "expected an array of " + std::to_string(frame_count()) +
                     " lists of hand vertex indices, one per frame");
    return std::nullopt;
  }
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t t = 0; t < frames->size(); ++t) {
    const json& list = (*frames)[t];
    std::vector<std::uint32_t> indices;
    bool ok = list.is_array();
    for (std::size_t i = 0; ok && i < list.size(); ++i) {
      ok = list[i].is_number_unsigned() && list[i].get<std::uint64_t>() < vertex_count;
      if (ok) indices.push_back(list[i].get<std::uint32_t>());
    }
    if (!ok) {
      problems.add(file, index_path("frames", t),
                   "expected a list of vertex indices below " + std::to_string(vertex_count));
      return std::nullopt;
    }
    out.push_back(std::move(indices));
  }
  return out;
}

}  // namespace copvk::hit
