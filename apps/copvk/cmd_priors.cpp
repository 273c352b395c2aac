#include <filesystem>
#include <iostream>
#include <map>
#include <utility>

#include "bundle_options.h"
#include "commands.h"
#include "cop/eigen_pose.h"
#include "copvk/cop/segment_input.h"
#include "copvk/engine/error.h"
#include "copvk/optim/hands/palm_frame.h"
#include "copvk/optim/solver/grasp_priors.h"
#include "hit/bundle.h"
#include "hit/grasp_priors_file.h"
#include "interrupt.h"

namespace copvk::cli {
namespace {

using Group = std::pair<std::string, std::string>;  // category, hand

// The ground-truth T_hand_from_object, by hand side, of every frame of the bundle's stable
// segments that sees the segment's hand and has the object's ground truth; in the palm frame
// (copvk/optim/hands/palm_frame.h), T_palm_from_object, where `palm` (frames whose hand regions
// define no palm are left out). The exact camera where the bundle has it, else the frame's;
// without either the camera frame is the world frame.
std::map<std::string, std::vector<ObjectInHand>> stable_grasp_samples(const hit::Bundle& b,
                                                                      bool palm) {
  if (!b.ground_truth || b.ground_truth->T_world_from_object.empty())
    fail_input(b.directory.string() + ": no ground_truth.T_world_from_object to make priors from");
  const auto& gt = *b.ground_truth;
  std::map<std::string, std::vector<ObjectInHand>> out;
  bool has_stable = false;
  for (const hit::Segment& s : b.segments) {
    if (s.type != hit::SegmentType::Stable) continue;
    has_stable = true;
    const hit::HandTrack& hand = b.hands.at(*s.hand);
    for (std::size_t i = s.first_index; i <= s.last_index; ++i) {
      const auto& camera_hand = hand.T_camera_from_hand[i];
      const auto& world_object = gt.T_world_from_object[i];
      if (!camera_hand || !world_object) continue;
      const auto& camera = !gt.T_world_from_camera.empty() && gt.T_world_from_camera[i]
                               ? gt.T_world_from_camera[i]
                               : b.frames[i].T_world_from_camera;
      const Eigen::Isometry3d world_camera =
          camera ? cop::isometry(*camera) : Eigen::Isometry3d::Identity();
      Eigen::Isometry3d hand_object = cop::isometry(*camera_hand).inverse() *
                                      world_camera.inverse() * cop::isometry(*world_object);
      if (palm) {
        const HandContacts h = cop::hand_contacts(hand, {i}, {cop::isometry(*camera_hand)});
        const auto hand_palm =
            palm_frame(h.positions, h.normals, h.region_offsets, h.fingertip_regions);
        if (!hand_palm) continue;
        hand_object = hand_palm->inverse() * hand_object;
      }
      out[*s.hand].push_back({hand_object.linear(), hand_object.translation()});
    }
  }
  if (!has_stable) fail_input(b.directory.string() + ": no stable segment to make priors from");
  if (out.empty())
    fail_input(b.directory.string() +
               ": no frame of its stable segments sees the segment's hand and has the object's "
               "ground truth" +
               (palm ? std::string(" and a hand whose contact regions define a palm frame") : ""));
  return out;
}

std::string sizes(const std::vector<GraspPrior>& poses) {
  std::string out;
  for (const GraspPrior& p : poses) out += (out.empty() ? "" : " ") + std::to_string(p.members);
  return out;
}

}  // namespace

void add_priors_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "priors",
      "Cluster bundles' ground-truth stable grasps into object-in-hand priors per category "
      "and hand (k-means on axis-angle)");
  auto bundles = std::make_shared<std::vector<std::string>>();
  auto output = std::make_shared<std::string>();
  auto k = std::make_shared<std::size_t>(10);
  auto frame = std::make_shared<std::string>("palm");
  auto hand_frame = std::make_shared<std::string>();
  cmd->add_option("BUNDLE", *bundles, "HIT bundles with ground truth and stable segments")
      ->required();
  cmd->add_option("-o,--output", *output, "Priors file to write (JSON)")->required();
  cmd->add_option("--k", *k, "Clusters per category and hand")->check(CLI::Range(1, 1000));
  cmd->add_option("--frame", *frame,
                  "Hand frame of the poses: palm (from the hands' contact regions, the same for "
                  "every hand model) or hand (the bundles' T_camera_from_hand)")
      ->check(CLI::IsMember({"palm", "hand"}));
  cmd->add_option("--hand-frame", *hand_frame,
                  "What the hand frame is, in words, recorded in the file");
  auto load = std::make_shared<hit::LoadOptions>();
  add_bundle_options(*cmd, *load);
  cmd->callback([bundles, output, k, frame, hand_frame, load] {
    const bool palm = *frame == "palm";
    std::map<Group, std::vector<ObjectInHand>> samples;
    std::map<Group, std::size_t> bundle_counts;
    for (const std::string& path : *bundles) {
      stop_if_interrupted();
      const hit::Bundle b = hit::load_bundle(path, *load);
      for (auto& [side, list] : stable_grasp_samples(b, palm)) {
        const Group group{b.object.category, side};
        auto& all = samples[group];
        all.insert(all.end(), list.begin(), list.end());
        ++bundle_counts[group];
      }
    }
    cop::GraspPriors priors;
    priors.frame = palm ? cop::PriorFrame::Palm : cop::PriorFrame::Hand;
    priors.hand_frame =
        !hand_frame->empty() ? *hand_frame
        : palm ? "the palm frame of the hands' contact regions (docs/format.md): origin at the "
                 "mean of the palm regions' centroids, z the normal of the plane fitted to "
                 "them (out of the palm), x toward the mean of the fingertip regions' "
                 "centroids"
               : "the frame of the bundles' hands.<side>.T_camera_from_hand";
    for (auto& [group, list] : samples) {
      stop_if_interrupted();
      cop::GraspPriorSet set{group.first, group.second, list.size(), cluster_grasps(list, *k)};
      std::cout << group.first << " " << group.second << ": " << list.size() << " samples from "
                << bundle_counts[group] << " bundles, " << set.poses.size() << " clusters (sizes "
                << sizes(set.poses) << ")\n";
      priors.sets.push_back(std::move(set));
    }
    hit::write_grasp_priors(*output, priors);
    std::cout << "wrote " << *output << ": " << priors.sets.size() << " (category, hand) groups\n";
  });
}

}  // namespace copvk::cli
