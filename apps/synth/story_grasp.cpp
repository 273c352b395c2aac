#include <algorithm>
#include <cmath>

#include "copvk/optim/geometry/kabsch.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "synth/story_director.h"

namespace copvk::synth::director {

Pose Director::rest_pose(const Vector3d& at, double yaw) const {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, kUp).toRotationMatrix();
  p.translation() = Vector3d(at.x(), at.y(), -z_min_);
  return p;
}

HandSide Director::side_of(const std::optional<std::string>& hand) {
  return hand && *hand == "left" ? HandSide::Left : HandSide::Right;
}

Vector3d Director::object_vertex(std::size_t i) const {
  return {vertices_[3 * i], vertices_[3 * i + 1], vertices_[3 * i + 2]};
}

bool Director::touches(const std::vector<double>& hand, const std::vector<std::uint32_t>& vertices,
                       const Pose& T_object_from_hand, double reach) const {
  const auto at = [&](std::uint32_t v) {
    return T_object_from_hand * Vector3d(hand[3 * v], hand[3 * v + 1], hand[3 * v + 2]);
  };
  for (std::uint32_t v : vertices)
    if (distance_.near_surface(at(v), reach)) return true;
  for (std::size_t i = 0; i < vertices.size(); i += 4)
    if (distance_.inside(at(vertices[i]))) return true;
  return false;
}

double Director::close_finger(const HandRig& rig, int f, const Pose& T_object_from_hand) const {
  const auto touching = [&](double c) {
    Closure closure{};
    closure[f] = c;
    return touches(rig.pose_vertices(rig.closure_pose(closure)), rig.finger_vertices(f),
                   T_object_from_hand, kTouch);
  };
  double lo = 0;
  for (double c = kClosureStep; c <= 1 + 1e-9; c += kClosureStep) {
    if (touching(c)) {
      double hi = c;
      for (int i = 0; i < 6; ++i) {
        const double mid = 0.5 * (lo + hi);
        (touching(mid) ? hi : lo) = mid;
      }
      return lo;
    }
    lo = c;
  }
  return 1;
}

std::vector<std::size_t> Director::grasp_sites(const Vector3d& toward_hand) {
  const Pose& O = world_.object;
  const double h = z_max_ - z_min_;
  const std::size_t n = normals_.size() / 3;
  std::vector<double> score(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d normal(normals_[3 * i], normals_[3 * i + 1], normals_[3 * i + 2]);
    const double z = vertices_[3 * i + 2];
    const double height_ok = (z > z_min_ + 0.25 * h && z < z_min_ + 0.6 * h) ? 0 : -1;
    score[i] = (O.linear() * normal).dot(toward_hand) - 2 * std::abs(normal.z()) + height_ok +
               0.3 * random_.uniform();
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  std::vector<std::size_t> sites;
  for (std::size_t i : order) {
    if (sites.size() == kSites) break;
    const bool apart = std::all_of(sites.begin(), sites.end(), [&](std::size_t j) {
      return (object_vertex(i) - object_vertex(j)).norm() >= kSiteSpacing;
    });
    if (apart) sites.push_back(i);
  }
  return sites;
}

std::pair<Pose, Grip> Director::plan_grasp(HandSide side) {
  const HandRig& rig = rigs_[side_index(side)];
  const Pose& O = world_.object;
  const std::vector<std::size_t> sites =
      grasp_sites(horizontal(idle_[side_index(side)].translation() - O.translation()));
  const double roll = random_.uniform(-15, 15) * kDeg;
  const HandMesh open = rig.pose(rig.closure_pose({}));
  Vector3d palm = Vector3d::Zero();
  for (std::size_t r : kPalmRegions) palm += HandRig::region_centroid(open, r) / 3.0;
  std::vector<std::uint32_t> all(open.vertices.size() / 3);
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;

  // Held against the object, the fingers wrap it and touch first with their middle bones, the
  // tips left hovering; a little further off they curl onto it tip first, as in a real grasp
  // (and as E_pull assumes). The palm's place, its site, its distance and the site's offset
  // toward the finger roots, is the one that leaves the fingertips closest to the surface. A
  // site next to a handle leaves fingers closing in the air beside it, so several are tried.
  Pose best_W = Pose::Identity();
  Grip best_grip;
  double best_gaps = 1e30;
  std::vector<Vector3d> tried;  // places evaluated: near distances often back off to one place
  // A place where every fingertip touches ends the search.
  const double touching = kFingers * kTouch + 1e-4;
  for (std::size_t site : sites) {
    if (best_gaps <= touching) break;
    const Vector3d n_site(normals_[3 * site], normals_[3 * site + 1], normals_[3 * site + 2]);
    const Vector3d out = horizontal(O.linear() * n_site);
    Pose W = Pose::Identity();
    W.linear() = Eigen::AngleAxisd(roll, out).toRotationMatrix() * hand_axes(side, out, kUp);
    for (double toward_fingers : kSiteTowardFingers)
      for (int g = 0; g < kPalmGapSteps && best_gaps > touching; ++g) {
        W.translation() = O * object_vertex(site) + out * (kPalmGap + g * kPalmGapStep) -
                          W.linear() * palm - W.linear().col(0) * toward_fingers;
        for (int step = 0; step < 40 && touches(open.vertices, all, O.inverse() * W, 0.001); ++step)
          W.translation() += out * 0.002;
        const bool seen = std::any_of(tried.begin(), tried.end(), [&](const Vector3d& p) {
          return (p - W.translation()).norm() < 1e-9;
        });
        if (seen) continue;
        tried.push_back(W.translation());
        Grip grip;
        const Pose T_object_from_hand = O.inverse() * W;
        for (int f = 0; f < kFingers; ++f)
          grip.closure[f] = close_finger(rig, f, T_object_from_hand);
        grip.T_hand_from_object = T_object_from_hand.inverse();
        const double gaps = fingertip_gaps(rig, grip);
        if (gaps < best_gaps - 1e-4) {
          best_gaps = gaps;
          best_W = W;
          best_grip = grip;
        }
      }
  }
  // Fingers left off the object: opened from half the closure that touches, past the open
  // hand into extension where needed, until their tips are at least kOffGap from it.
  if (fingers_off_ > 0)
    for (int f = 2; f < kFingers; ++f)
      if (random_.uniform() < fingers_off_) {
        best_grip.off[f] = true;
        double& c = best_grip.closure[f];
        c *= 0.5;
        while (c > kMostExtended &&
               fingertip_gap(rig, rig.pose_vertices(rig.closure_pose(best_grip.closure)), best_grip,
                             f) < kOffGap)
          c -= 0.05;
      }
  anchor(rig, best_grip);
  return {best_W, best_grip};
}

double Director::fingertip_gap(const HandRig& rig, const std::vector<double>& hand,
                               const Grip& grip, int f) const {
  const Pose T_object_from_hand = grip.T_hand_from_object.inverse();
  double gap = 0.03;
  for (std::uint32_t v : rig.contact_regions()[f]) {
    const Vector3d p(hand[3 * v], hand[3 * v + 1], hand[3 * v + 2]);
    gap = std::min(gap, distance_.unsigned_distance(T_object_from_hand * p));
  }
  return gap;
}

double Director::fingertip_gaps(const HandRig& rig, const Grip& grip) const {
  const std::vector<double> hand = rig.pose_vertices(rig.closure_pose(grip.closure));
  double sum = 0;
  for (int f = 0; f < kFingers; ++f) sum += fingertip_gap(rig, hand, grip, f);
  return sum;
}

void Director::anchor(const HandRig& rig, Grip& grip) const {
  const HandMesh mesh = rig.pose(rig.closure_pose(grip.closure));
  const Pose T_object_from_hand = grip.T_hand_from_object.inverse();
  grip.regions.clear();
  grip.object_points.clear();
  for (std::size_t r = 0; r < mesh.contact_regions.size(); ++r) {
    const bool fingertip = r < std::size_t(kFingers);
    if (fingertip && (grip.closure[r] >= 1 || grip.off[r])) continue;  // not on the object
    grip.regions.push_back(r);
    grip.object_points.push_back(T_object_from_hand * HandRig::region_centroid(mesh, r));
  }
}

Pose Director::refit(const HandMesh& mesh, const Grip& grip) {
  std::vector<Vector3d> hand_points;
  for (std::size_t r : grip.regions) hand_points.push_back(HandRig::region_centroid(mesh, r));
  Pose T = Pose::Identity();
  T.matrix() = fit_rigid(grip.object_points, hand_points);
  return T;
}

Pose Director::palm_pivot(const HandRig& rig, const Grip& grip, const Eigen::Vector3d& axis,
                          double a) const {
  const HandMesh mesh = rig.pose(rig.closure_pose(grip.closure));
  Vector3d palm = Vector3d::Zero();
  for (std::size_t r : kPalmRegions) palm += HandRig::region_centroid(mesh, r) / 3.0;
  return rotation_about(palm, axis, a);
}

}  // namespace copvk::synth::director
