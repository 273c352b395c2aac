#include "synth/story.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "copvk/optim/kabsch.h"
#include "copvk/optim/mesh_distance.h"
#include "copvk/optim/mesh_normals.h"

namespace copvk::synth {
namespace {

using Eigen::Vector3d;
using hit::SegmentType;

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kTouch = 0.002;        // a closing finger stops within 2 mm of the surface
constexpr double kPalmGap = 0.006;      // palm centre to the grasp site, at the closest
constexpr double kPalmGapStep = 0.004;  // and the steps tried further off
constexpr int kPalmGapSteps = 8;
// The site's offset from the palm centre toward the finger roots: centred on the palm, most
// fingers of the grasps closed in the air; searched over -3..3 cm along the fingers and
// -1..1 cm along the thumb, every grasp of the EPIC objects chose the farthest toward the roots.
constexpr double kSiteTowardFingers[3] = {0.03, 0.045, 0.06};
constexpr std::size_t kSites = 4;      // grasp sites tried, the hand placed at each
constexpr double kSiteSpacing = 0.02;  // apart on the object
constexpr double kPreGrasp = 0.08;     // approach distance along the palm normal
constexpr double kClosureStep = 0.04;  // closure search step, then bisection
constexpr double kOffGap = 0.01;       // a fingertip left off the object: at least this far
constexpr double kMostExtended = -1;   // closure of a finger opened past the open hand
constexpr std::size_t kPalmRegions[3] = {5, 6, 7};
const Vector3d kUp(0, 0, 1);

Vector3d horizontal(const Vector3d& v) {
  const Vector3d h(v.x(), v.y(), 0);
  return h.norm() > 1e-9 ? h.normalized() : Vector3d(1, 0, 0);
}

// A hand frame whose palm faces -`palm_out`, thumb side along `thumb`: the rig's frame has -z
// as the palm normal and the thumb along +y (right) or -y (left).
Eigen::Matrix3d hand_axes(HandSide side, const Vector3d& palm_out, const Vector3d& thumb) {
  const Vector3d z = palm_out.normalized();
  const Vector3d y = (side == HandSide::Right ? thumb : Vector3d(-thumb)).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z).normalized();
  R.col(1) = z.cross(R.col(0));
  R.col(2) = z;
  return R;
}

// What the holding hand keeps: its closure, its pose of the object, and the object points
// that sit under its fingertips and palm (refitted each stable frame).
struct Grip {
  Closure closure{};
  std::array<bool, kFingers> off{};  // fingers held short of the object
  Pose T_hand_from_object = Pose::Identity();
  std::vector<std::size_t> regions;
  std::vector<Vector3d> object_points;
};

struct World {
  Pose object = Pose::Identity();
  std::array<HandState, 2> hands;
};

class Director {
 public:
  Director(const io::TriangleMesh& mesh, const std::array<HandRig, 2>& rigs, double fingers_off,
           Random& random)
      : vertices_(mesh.vertices.begin(), mesh.vertices.end()),
        distance_(vertices_, mesh.faces),
        normals_(angle_weighted_normals(mesh.vertices, mesh.faces)),
        rigs_(rigs),
        fingers_off_(fingers_off),
        random_(random) {
    Vector3d lo = object_vertex(0), hi = lo;
    for (std::size_t i = 0; i < vertices_.size() / 3; ++i) {
      lo = lo.cwiseMin(object_vertex(i));
      hi = hi.cwiseMax(object_vertex(i));
    }
    z_min_ = lo.z();
    z_max_ = hi.z();
    centre_ = 0.5 * (lo + hi);
    const double azimuth = random_.uniform(0, 2 * std::numbers::pi);
    to_camera_ = Vector3d(std::cos(azimuth), std::sin(azimuth), 0);
    world_.object = rest_pose(Vector3d::Zero(), random_.uniform(0, 2 * std::numbers::pi));
    const Vector3d right = (-to_camera_).cross(kUp);
    for (HandSide s : {HandSide::Left, HandSide::Right}) {
      const Vector3d at =
          to_camera_ * 0.33 + right * (s == HandSide::Right ? 0.18 : -0.18) + Vector3d(0, 0, 0.03);
      Pose idle = Pose::Identity();
      idle.linear() = hand_axes(s, kUp, s == HandSide::Right ? Vector3d(-right) : right);
      idle.translation() = at;
      idle_[side_index(s)] = idle;
      world_.hands[side_index(s)] = {idle, rigs_[side_index(s)].closure_pose({})};
    }
  }

  Vector3d to_camera() const { return to_camera_; }
  // The centre of the object's bounding box, object frame.
  Vector3d centre() const { return centre_; }

  void run(const std::vector<PlannedSegment>& segments, std::vector<FrameTruth>& frames) {
    if (!segments.empty() && segments.front().type == SegmentType::Stable)
      start_held(*segments.front().hand);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const std::function<void(double)> motion =
          plan(segments[i], i + 1 < segments.size() ? &segments[i + 1] : nullptr);
      const int n = segments[i].frames;
      for (int k = (i == 0 ? 0 : 1); k < n; ++k) {
        motion(double(k) / (n - 1));
        FrameTruth f;
        f.T_world_from_object = world_.object;
        f.hands = world_.hands;
        frames.push_back(f);
        ++clock_;
      }
    }
  }

  // Gives every hand segment its hand: the holder's while the object stays held, else its own,
  // the next stable grasp's, or `main`.
  static void resolve_hands(std::vector<PlannedSegment>& segments, HandSide main) {
    std::optional<std::string> holder;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      auto& s = segments[i];
      if (s.type == SegmentType::Static) {
        s.hand.reset();
        holder.reset();
        continue;
      }
      if (holder && s.transition != Transition::PickUp && s.transition != Transition::Nudge) {
        s.hand = holder;
      } else if (!s.hand) {
        for (std::size_t j = i + 1; j < segments.size() && !s.hand; ++j)
          if (segments[j].type == SegmentType::Stable) s.hand = segments[j].hand;
        if (!s.hand) s.hand = side_name(main);
      }
      const bool holds = s.type == SegmentType::Stable || s.transition == Transition::PickUp ||
                         s.transition == Transition::Regrasp;
      holder = holds ? s.hand : std::nullopt;
    }
  }

 private:
  Pose rest_pose(const Vector3d& at, double yaw) const {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(yaw, kUp).toRotationMatrix();
    p.translation() = Vector3d(at.x(), at.y(), -z_min_);
    return p;
  }

  static HandSide side_of(const std::optional<std::string>& hand) {
    return hand && *hand == "left" ? HandSide::Left : HandSide::Right;
  }

  Vector3d object_vertex(std::size_t i) const {
    return {vertices_[3 * i], vertices_[3 * i + 1], vertices_[3 * i + 2]};
  }

  // Whether any of `vertices` (of a mesh posed in the hand frame) is within `reach` of the
  // object's surface or inside it. Inside is tested on every 4th vertex only: the winding number
  // costs most of the generator's time, and a finger that has gone in has many vertices inside.
  bool touches(const std::vector<double>& hand, const std::vector<std::uint32_t>& vertices,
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

  // The smallest closure at which finger f touches the object (1 where it never does).
  double close_finger(const HandRig& rig, int f, const Pose& T_object_from_hand) const {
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

  // Up to kSites vertices where a hand coming from `toward_hand` (world) may take the object,
  // best first: normal facing the hand and near horizontal, 25-60 % of the height, at least
  // kSiteSpacing apart.
  std::vector<std::size_t> grasp_sites(const Vector3d& toward_hand) {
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

  // Where the hand of `side` takes the object resting at world_.object: a site on the object's
  // side facing the hand, palm against it, thumb up, fingers closed until they touch.
  std::pair<Pose, Grip> plan_grasp(HandSide side) {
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
          for (int step = 0; step < 40 && touches(open.vertices, all, O.inverse() * W, 0.001);
               ++step)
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
                 fingertip_gap(rig, rig.pose_vertices(rig.closure_pose(best_grip.closure)),
                               best_grip, f) < kOffGap)
            c -= 0.05;
        }
    anchor(rig, best_grip);
    return {best_W, best_grip};
  }

  // Fingertip f's distance to the object, the hand posed as `hand` (V x 3, hand frame) holding
  // it as `grip` does; at most 3 cm.
  double fingertip_gap(const HandRig& rig, const std::vector<double>& hand, const Grip& grip,
                       int f) const {
    const Pose T_object_from_hand = grip.T_hand_from_object.inverse();
    double gap = 0.03;
    for (std::uint32_t v : rig.contact_regions()[f]) {
      const Vector3d p(hand[3 * v], hand[3 * v + 1], hand[3 * v + 2]);
      gap = std::min(gap, distance_.unsigned_distance(T_object_from_hand * p));
    }
    return gap;
  }

  // Summed over the fingertips: each one's distance to the object at the grip's closure.
  double fingertip_gaps(const HandRig& rig, const Grip& grip) const {
    const std::vector<double> hand = rig.pose_vertices(rig.closure_pose(grip.closure));
    double sum = 0;
    for (int f = 0; f < kFingers; ++f) sum += fingertip_gap(rig, hand, grip, f);
    return sum;
  }

  // The object points under the touching fingertips and the palm, for refitting.
  void anchor(const HandRig& rig, Grip& grip) const {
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

  // The object's pose in the hand that keeps the anchored points under the hand's regions.
  static Pose refit(const HandMesh& mesh, const Grip& grip) {
    std::vector<Vector3d> hand_points;
    for (std::size_t r : grip.regions) hand_points.push_back(HandRig::region_centroid(mesh, r));
    Pose T = Pose::Identity();
    T.matrix() = fit_rigid(grip.object_points, hand_points);
    return T;
  }

  Pose palm_pivot(const HandRig& rig, const Grip& grip, const Eigen::Vector3d& axis,
                  double a) const {
    const HandMesh mesh = rig.pose(rig.closure_pose(grip.closure));
    Vector3d palm = Vector3d::Zero();
    for (std::size_t r : kPalmRegions) palm += HandRig::region_centroid(mesh, r) / 3.0;
    return rotation_about(palm, axis, a);
  }

  void idle_all(double drift_phase) {
    for (int s = 0; s < 2; ++s) {
      if (holder_ && *holder_ == s) continue;
      if (active_ && *active_ == s) continue;
      Pose p = idle_[s];
      p.translation().z() += 0.004 * std::sin(2 * std::numbers::pi * (clock_ / 75.0 + s * 0.3));
      p.translation() += 0.003 * std::sin(drift_phase + s) * to_camera_;
      world_.hands[s] = {p, rigs_[s].closure_pose({})};
    }
  }

  Closure scaled(const Closure& c, const std::function<double(int)>& factor) const {
    Closure out{};
    for (int f = 0; f < kFingers; ++f) out[f] = std::clamp(c[f] * factor(f), 0.0, 1.0);
    return out;
  }

  void start_held(const std::string& hand) {
    const HandSide side = side_of(hand);
    auto [W, grip] = plan_grasp(side);
    const Pose lifted = translation(kUp * 0.06) * W;
    grip_ = grip;
    holder_ = side_index(side);
    world_.hands[*holder_] = {lifted, rigs_[*holder_].closure_pose(grip.closure)};
    world_.object = lifted * grip.T_hand_from_object;
  }

  // `next`: the segment after `seg`, or null.
  std::function<void(double)> plan(const PlannedSegment& seg, const PlannedSegment* next) {
    if (seg.type == SegmentType::Static) return plan_static();
    if (seg.type == SegmentType::Stable)
      return plan_stable(next && next->transition == Transition::Release);
    switch (seg.transition) {
      case Transition::PickUp:
        return plan_pick_up(side_of(seg.hand), 0.03);
      case Transition::Release:
        return plan_release(0.1, 0.18);
      case Transition::Regrasp:
        return plan_regrasp();
      case Transition::Nudge:
      case Transition::None:
        return plan_nudge(side_of(seg.hand));
    }
    return plan_static();
  }

  std::function<void(double)> plan_static() {
    const double phase0 = random_.uniform(0, 6.28);
    return [this, phase0](double u) { idle_all(phase0 + 3 * u); };
  }

  std::function<void(double)> plan_pick_up(HandSide side, double lift) {
    const int s = side_index(side);
    active_ = s;
    auto [W_grasp, grip] = plan_grasp(side);
    const Pose start = world_.hands[s].T_world_from_hand, rest = world_.object;
    const Pose pre = translation(W_grasp.linear().col(2) * kPreGrasp) * W_grasp;
    const double slip = random_.uniform(4, 10) * kDeg * (random_.uniform() < 0.5 ? -1 : 1);
    const Pose T_hand_from_object = grip.T_hand_from_object;
    grip_ = grip;
    holder_ = s;
    const HandRig& rig = rigs_[s];
    return [=, this, &rig](double u) {
      idle_all(u);
      Pose W = u < 0.45 ? blend(start, pre, ease(phase(u, 0, 0.45)))
                        : blend(pre, W_grasp, ease(phase(u, 0.45, 0.7)));
      W = translation(kUp * lift * ease(phase(u, 0.75, 1))) * W;
      const Closure c = scaled(
          grip.closure, [u](int f) { return ease(phase(u, 0.55 + 0.035 * f, 0.78 + 0.035 * f)); });
      world_.hands[s] = {W, rig.closure_pose(c)};
      const double a = slip * std::sin(std::numbers::pi * phase(u, 0.75, 1));
      world_.object =
          u <= 0.75 ? rest : W * palm_pivot(rig, grip, Vector3d(0, 1, 0), a) * T_hand_from_object;
    };
  }

  // The object travels with the hand; with `set_down` (a release follows) the hand puts it
  // down upright at its new place by the end, so that the release only opens the hand.
  std::function<void(double)> plan_stable(bool set_down) {
    const int s = *holder_;
    const HandRig& rig = rigs_[s];
    const Pose W0 = world_.hands[s].T_world_from_hand;
    const Vector3d c0 = world_.object.translation();
    // Toward a point 8-16 cm above the table, 3-10 cm from where the object first rested on the
    // side away from the camera (clear of the idle hands), so that consecutive stable segments
    // keep the object near the action.
    const double heading =
                     std::atan2(-to_camera_.y(), -to_camera_.x()) + random_.uniform(-90, 90) * kDeg,
                 reach = random_.uniform(0.03, 0.1);
    const Vector3d target(reach * std::cos(heading), reach * std::sin(heading),
                          -z_min_ + random_.uniform(0.08, 0.16));
    const Vector3d rise(0, 0, target.z() - c0.z()),
        travel(target.x() - c0.x(), target.y() - c0.y(), 0);
    const Vector3d tilt_axis = horizontal(W0.linear().col(0));
    const double tilt = random_.uniform(20, 50) * kDeg * (random_.uniform() < 0.5 ? -1 : 1);
    Closure rate{}, offset{};
    for (int f = 0; f < kFingers; ++f) {
      rate[f] = random_.uniform(1, 3);
      offset[f] = random_.uniform(0, 6.28);
    }
    const Grip grip = grip_;
    // Lift, travel and a pour-like tilt and back, all done by u = 0.7.
    const auto carry = [=](double u) {
      const Vector3d d = rise * ease(phase(u, 0, 0.3)) + travel * ease(phase(u, 0.15, 0.6));
      const double a = tilt * std::sin(std::numbers::pi * phase(u, 0.2, 0.65));
      return Pose(rotation_about(c0 + d, tilt_axis, a) * translation(d) * W0);
    };
    const Pose O_carried = carry(0.7) * grip.T_hand_from_object;
    const Pose rest = rest_pose(O_carried.translation(),
                                std::atan2(O_carried.linear()(1, 0), O_carried.linear()(0, 0)));
    const Pose W_rest = rest * grip.T_hand_from_object.inverse();
    return [=, this, &rig](double u) {
      idle_all(u);
      const Pose W =
          set_down && u > 0.7 ? blend(carry(0.7), W_rest, ease(phase(u, 0.7, 1))) : carry(u);
      // The fingers keep moving a little while carrying; the object follows the fingertips.
      Closure c = grip.closure;
      for (int f = 0; f < kFingers; ++f)
        if (c[f] < 1)
          c[f] = std::clamp(c[f] + 0.05 * std::sin(std::numbers::pi * phase(u, 0, 0.7)) *
                                       std::sin(2 * std::numbers::pi * rate[f] * u + offset[f]),
                            0.0, 0.999);
      const std::vector<double> theta = rig.closure_pose(c);
      const Pose T_hand_from_object = refit(rig.pose(theta), grip);
      world_.hands[s] = {W, theta};
      world_.object = W * T_hand_from_object;
      grip_.T_hand_from_object = T_hand_from_object;
    };
  }

  // Sets the object down (unless it already rests upright on the table, put there by the stable
  // grasp before) `near`-`far` to a side at a new yaw, opens the fingers one by one, backs off
  // and returns to idle.
  std::function<void(double)> plan_release(double near, double far) {
    const int s = *holder_;
    active_ = s;
    const HandRig& rig = rigs_[s];
    const Pose O0 = world_.object;
    const Pose T_object_from_hand = grip_.T_hand_from_object.inverse();
    const bool resting = std::abs(O0.translation().z() + z_min_) < 1e-3 &&
                         O0.linear().col(2).dot(kUp) > std::cos(1 * kDeg);
    const Vector3d right = (-to_camera_).cross(kUp);
    const Vector3d place = right * random_.uniform(near, far) * (random_.uniform() < 0.5 ? -1 : 1) +
                           to_camera_ * random_.uniform(-0.03, 0.05);
    const Pose rest = resting ? O0
                              : rest_pose(place, std::atan2(O0.linear()(1, 0), O0.linear()(0, 0)) +
                                                     random_.uniform(-60, 60) * kDeg);
    const double put_down = resting ? 0 : 0.4;  // end of the carry to the table
    // The fingers open one by one while the palm draws back, so the contacts change at once.
    const double open = put_down, backed_off = open + 0.45, open_span = 0.1;
    const Closure closure = grip_.closure;
    const Pose W_rest = rest * T_object_from_hand;
    const Pose backed = translation(W_rest.linear().col(2) * kPreGrasp) * W_rest;
    const Pose idle = idle_[s];
    holder_.reset();
    return [=, this, &rig](double u) {
      idle_all(u);
      const double m = ease(phase(u, 0, put_down));
      Pose O = resting ? rest : blend(O0, rest, m);
      if (!resting) O.translation().z() += 0.04 * std::sin(std::numbers::pi * m) * (1 - m);
      Pose W = O * T_object_from_hand;
      if (u > open)
        W = u < backed_off ? blend(W_rest, backed, ease(phase(u, open, backed_off)))
                           : blend(backed, idle, ease(phase(u, backed_off, 1)));
      const Closure c = scaled(closure, [=](int f) {
        return 1 - ease(phase(u, open + 0.03 * f, open + open_span + 0.03 * f));
      });
      world_.hands[s] = {W, rig.closure_pose(c)};
      world_.object = O;
      if (u >= 1) active_.reset();
    };
  }

  std::function<void(double)> plan_regrasp() {
    const int s = *holder_;
    const HandRig& rig = rigs_[s];
    const Pose W0 = world_.hands[s].T_world_from_hand;
    const Grip before = grip_;
    const double slip = random_.uniform(8, 15) * kDeg * (random_.uniform() < 0.5 ? -1 : 1);
    const Pose S = palm_pivot(rig, before, Vector3d(0, 1, 0), slip);
    Grip after = before;
    after.T_hand_from_object = S * before.T_hand_from_object;
    anchor(rig, after);
    grip_ = after;
    return [=, this, &rig](double u) {
      idle_all(u);
      const Pose slipping =
          palm_pivot(rig, before, Vector3d(0, 1, 0), slip * ease(phase(u, 0.2, 0.7)));
      const Closure c =
          scaled(before.closure, [u](int) { return 1 - 0.4 * std::sin(std::numbers::pi * u); });
      world_.hands[s] = {W0, rig.closure_pose(c)};
      world_.object = W0 * slipping * before.T_hand_from_object;
    };
  }

  // A short push: picked up a little, set down close by, within one unstable segment.
  std::function<void(double)> plan_nudge(HandSide side) {
    auto pick = plan_pick_up(side, 0.015);
    std::function<void(double)> put;
    return [this, pick, put](double u) mutable {
      if (u <= 0.5) return pick(u / 0.5);
      if (!put) put = plan_release(0.03, 0.06);
      put((u - 0.5) / 0.5);
    };
  }

  std::vector<double> vertices_;
  MeshDistance distance_;
  std::vector<float> normals_;
  const std::array<HandRig, 2>& rigs_;
  double fingers_off_;
  Random& random_;
  double z_min_ = 0, z_max_ = 0;
  Vector3d centre_;
  Vector3d to_camera_;
  World world_;
  std::array<Pose, 2> idle_{Pose::Identity(), Pose::Identity()};
  std::optional<int> holder_, active_;
  Grip grip_;
  long clock_ = 0;
};

// A head-mounted camera: it looks down at the action from 0.3-0.7 m, follows it smoothly, and
// jitters like a head.
std::vector<Pose> camera_path(const std::vector<FrameTruth>& frames, const Vector3d& to_camera,
                              const Vector3d& object_centre, Random& random) {
  const double distance = random.uniform(0.35, 0.65), pitch = random.uniform(35, 55) * kDeg;
  std::array<double, 9> freq{}, phase0{};
  for (int i = 0; i < 9; ++i) {
    freq[i] = random.uniform(0.2, 1.2) / 30.0;  // cycles per frame at 30 fps
    phase0[i] = random.uniform(0, 2 * std::numbers::pi);
  }
  const auto wave = [&](int i, std::size_t t) {
    return std::sin(2 * std::numbers::pi * freq[i] * double(t) + phase0[i]);
  };
  const int n = static_cast<int>(frames.size());
  std::vector<Pose> path;
  for (int t = 0; t < n; ++t) {
    Vector3d focus = Vector3d::Zero();
    int count = 0;
    for (int k = std::max(0, t - 15); k <= std::min(n - 1, t + 15); ++k, ++count)
      focus += frames[k].T_world_from_object * object_centre;
    focus /= count;
    // Between where the object first rested (the world origin) and where it is now.
    focus = 0.5 * (focus + Vector3d(0, 0, object_centre.z()));
    Vector3d eye = focus + distance * (std::cos(pitch) * to_camera + std::sin(pitch) * kUp);
    eye += 0.01 * Vector3d(wave(0, t), wave(1, t), wave(2, t));
    const Vector3d z = (focus - eye).normalized();
    const Vector3d x = z.cross(kUp).normalized();
    Pose T = Pose::Identity();
    T.linear().col(0) = x;
    T.linear().col(1) = z.cross(x);
    T.linear().col(2) = z;
    const Eigen::Matrix3d jitter = (Eigen::AngleAxisd(1.5 * kDeg * wave(3, t), Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(1.5 * kDeg * wave(4, t), Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(1.0 * kDeg * wave(5, t), Vector3d::UnitZ()))
                                       .toRotationMatrix();
    T.linear() = T.linear() * jitter;
    T.translation() = eye;
    path.push_back(T);
  }
  return path;
}

}  // namespace

Story make_story(const io::TriangleMesh& object, std::vector<PlannedSegment> segments,
                 const std::array<HandRig, 2>& rigs, HandSide main_side, double fingers_off,
                 Random& random) {
  Story story;
  Director::resolve_hands(segments, main_side);
  Director director(object, rigs, fingers_off, random);
  director.run(segments, story.frames);
  const auto cameras = camera_path(story.frames, director.to_camera(), director.centre(), random);
  for (std::size_t t = 0; t < story.frames.size(); ++t)
    story.frames[t].T_world_from_camera = cameras[t];
  story.segments = std::move(segments);
  return story;
}

}  // namespace copvk::synth
