#include "eval/run_metrics.h"

#include <map>

#include "cop/eigen_pose.h"
#include "copvk/optim/metrics/contact_metrics.h"
#include "copvk/optim/metrics/pose_metrics.h"
#include "eval/eval_object.h"
#include "eval/frame_ious.h"
#include "eval/ground_truth_pose.h"
#include "hit/grasp_timeline.h"

namespace copvk::eval {
namespace {

template <typename T>
std::optional<double> mean(const std::vector<T>& values) {
  if (values.empty()) return std::nullopt;
  double sum = 0;
  for (const T& v : values) sum += double(v);
  return sum / double(values.size());
}

// The hand's vertices of frame i in the predicted object's unscaled frame, and the contact
// threshold there.
ContactSet predicted_contacts(const MeshDistance& surface, const hit::HandTrack& hand,
                              std::size_t i, const cop::FramePose& pose) {
  const Eigen::Isometry3d object_from_camera = cop::isometry(pose.T_camera_from_object).inverse();
  std::vector<double> in_object(hand.vertex_count * 3);
  for (std::size_t v = 0; v < hand.vertex_count; ++v) {
    const float* p = &hand.vertices[(i * hand.vertex_count + v) * 3];
    const Eigen::Vector3d q = object_from_camera * Eigen::Vector3d(p[0], p[1], p[2]) / pose.scale;
    for (int k = 0; k < 3; ++k) in_object[3 * v + std::size_t(k)] = q[k];
  }
  return contact_set(surface, in_object, kContactDistance / pose.scale);
}

bool has_ground_truth_hands(const hit::Bundle& b) {
  if (!b.ground_truth || b.ground_truth->hands.empty()) return false;
  for (const auto& [side, hand] : b.ground_truth->hands)
    if (hand.contacts.empty() && b.ground_truth->T_world_from_object.empty()) return false;
  return true;
}

}  // namespace

RunMetrics evaluate_run(const Context& context, const hit::Bundle& bundle,
                        const std::vector<cop::FramePose>& poses) {
  const EvalObject object = eval_object(bundle);
  RunMetrics run;
  run.name = bundle.name;
  run.category = bundle.object.category;
  run.diameter_m = object.diameter_m;
  run.diameter_from_bundle = object.diameter_from_bundle;
  run.symmetries = object.symmetries.size();

  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < bundle.frames.size(); ++i) index_of[bundle.frames[i].number] = i;
  std::vector<const cop::FramePose*> pose_at(bundle.frames.size(), nullptr);
  for (const cop::FramePose& p : poses) pose_at.at(index_of.at(p.frame)) = &p;

  const std::vector<std::optional<double>> ious = frame_ious(context, bundle, object, pose_at);
  const MeshDistance surface(object.vertices, object.faces);
  std::map<std::string, std::vector<ContactSet>> truth_contacts;
  if (has_ground_truth_hands(bundle)) truth_contacts = hit::ground_truth_contacts(bundle);
  const std::array<Eigen::Isometry3d, 1> no_symmetry = {Eigen::Isometry3d::Identity()};

  for (std::size_t si = 0; si < bundle.segments.size(); ++si) {
    const hit::Segment& seg = bundle.segments[si];
    SegmentMetrics m;
    m.index = si;
    m.type = seg.type;
    m.hand = seg.hand;
    m.first = seg.first;
    m.last = seg.last;
    std::vector<double> add, add_plain, rotation, translation, iou;
    std::vector<ContactSet> predicted, truth;
    const hit::HandTrack* hand = nullptr;
    if (seg.hand && bundle.hands.count(*seg.hand)) hand = &bundle.hands.at(*seg.hand);
    const auto truth_sets = seg.hand ? truth_contacts.find(*seg.hand) : truth_contacts.end();
    for (std::size_t i = seg.first_index; i <= seg.last_index; ++i) {
      const cop::FramePose* p = pose_at[i];
      if (!p || p->segment != si) continue;
      ++m.frames;
      FrameMetrics& frame = run.frames.emplace_back();
      frame.frame = p->frame;
      frame.segment = si;
      frame.iou = ious[i];
      if (const auto gt = ground_truth_camera_from_object(bundle, i)) {
        const Eigen::Isometry3d pred = cop::isometry(p->T_camera_from_object);
        const PoseError e = pose_error(*gt, pred, p->scale, object.points, object.symmetries);
        add.push_back(e.add);
        frame.add_m = e.add;
        rotation.push_back(e.rotation_deg);
        translation.push_back(100 * e.translation);
        add_plain.push_back(pose_error(*gt, pred, p->scale, object.points, no_symmetry).add);
      }
      if (ious[i]) iou.push_back(*ious[i]);
      if (hand && hand->T_camera_from_hand[i])
        predicted.push_back(predicted_contacts(surface, *hand, i, *p));
      if (truth_sets != truth_contacts.end()) truth.push_back(truth_sets->second[i]);
    }
    m.pose_frames = add.size();
    m.add_m = mean(add);
    m.add_plain_m = mean(add_plain);
    m.rotation_deg = mean(rotation);
    m.translation_cm = mean(translation);
    if (m.add_m) {
      m.add_success.emplace();
      for (std::size_t k = 0; k < kAddThresholds.size(); ++k)
        (*m.add_success)[k] = *m.add_m < kAddThresholds[k] * run.diameter_m;
    }
    m.iou = mean(iou);
    if (seg.type != hit::SegmentType::Static) {
      if (!predicted.empty()) m.sca = stable_contact_agreement(predicted);
      if (!truth.empty()) m.sca_ground_truth = stable_contact_agreement(truth);
    }
    if (m.sca && m.add_success) m.sca_add = *m.sca * double((*m.add_success)[2]);
    if (m.sca && m.iou) {
      m.sca_iou_80 = *m.sca * double(*m.iou > 0.8);
      m.sca_iou_60 = *m.sca * double(*m.iou > 0.6);
    }
    run.segments.push_back(m);
  }
  return run;
}

}  // namespace copvk::eval
