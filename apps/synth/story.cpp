#include "synth/story.h"

#include <algorithm>
#include <cmath>

#include "copvk/optim/geometry/kabsch.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "synth/story_director.h"

namespace copvk::synth {
namespace director {

void Director::run(const std::vector<PlannedSegment>& segments, std::vector<FrameTruth>& frames) {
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

void Director::resolve_hands(std::vector<PlannedSegment>& segments, HandSide main) {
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

void Director::idle_all(double drift_phase) {
  for (int s = 0; s < 2; ++s) {
    if (holder_ && *holder_ == s) continue;
    if (active_ && *active_ == s) continue;
    Pose p = idle_[s];
    p.translation().z() += 0.004 * std::sin(2 * std::numbers::pi * (clock_ / 75.0 + s * 0.3));
    p.translation() += 0.003 * std::sin(drift_phase + s) * to_camera_;
    world_.hands[s] = {p, rigs_[s].closure_pose({})};
  }
}

Closure Director::scaled(const Closure& c, const std::function<double(int)>& factor) const {
  Closure out{};
  for (int f = 0; f < kFingers; ++f) out[f] = std::clamp(c[f] * factor(f), 0.0, 1.0);
  return out;
}

void Director::start_held(const std::string& hand) {
  const HandSide side = side_of(hand);
  auto [W, grip] = plan_grasp(side);
  const Pose lifted = translation(kUp * 0.06) * W;
  grip_ = grip;
  holder_ = side_index(side);
  world_.hands[*holder_] = {lifted, rigs_[*holder_].closure_pose(grip.closure)};
  world_.object = lifted * grip.T_hand_from_object;
}

std::function<void(double)> Director::plan(const PlannedSegment& seg, const PlannedSegment* next) {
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

std::function<void(double)> Director::plan_static() {
  const double phase0 = random_.uniform(0, 6.28);
  return [this, phase0](double u) { idle_all(phase0 + 3 * u); };
}

std::function<void(double)> Director::plan_pick_up(HandSide side, double lift) {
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

std::function<void(double)> Director::plan_stable(bool set_down) {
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

std::function<void(double)> Director::plan_release(double near, double far) {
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

std::function<void(double)> Director::plan_regrasp() {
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

std::function<void(double)> Director::plan_nudge(HandSide side) {
  auto pick = plan_pick_up(side, 0.015);
  std::function<void(double)> put;
  return [this, pick, put](double u) mutable {
    if (u <= 0.5) return pick(u / 0.5);
    if (!put) put = plan_release(0.03, 0.06);
    put((u - 0.5) / 0.5);
  };
}

namespace {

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

}  // namespace director

Story make_story(const io::TriangleMesh& object, std::vector<PlannedSegment> segments,
                 const std::array<HandRig, 2>& rigs, HandSide main_side, double fingers_off,
                 Random& random) {
  Story story;
  director::Director::resolve_hands(segments, main_side);
  director::Director director(object, rigs, fingers_off, random);
  director.run(segments, story.frames);
  const auto cameras =
      director::camera_path(story.frames, director.to_camera(), director.centre(), random);
  for (std::size_t t = 0; t < story.frames.size(); ++t)
    story.frames[t].T_world_from_camera = cameras[t];
  story.segments = std::move(segments);
  return story;
}

}  // namespace copvk::synth
