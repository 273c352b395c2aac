#pragma once
// The director of a generated timeline (synth/story.h): it plays each planned segment frame by
// frame, moving the object and the hands. story.cpp holds the choreography (the motions of
// each segment type, the camera), story_grasp.cpp the grasp planning (where the hand takes the
// object, how each finger closes onto it, the points that stay under the fingertips).
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "copvk/optim/geometry/mesh_distance.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "synth/story.h"

namespace copvk::synth::director {

using Eigen::Vector3d;
using hit::SegmentType;

inline constexpr double kDeg = std::numbers::pi / 180;
inline constexpr double kTouch = 0.002;        // a closing finger stops within 2 mm of the surface
inline constexpr double kPalmGap = 0.006;      // palm centre to the grasp site, at the closest
inline constexpr double kPalmGapStep = 0.004;  // and the steps tried further off
inline constexpr int kPalmGapSteps = 8;
// The site's offset from the palm centre toward the finger roots: centred on the palm, most
// fingers of the grasps closed in the air; searched over -3..3 cm along the fingers and
// -1..1 cm along the thumb, every grasp of the EPIC objects chose the farthest toward the roots.
inline constexpr double kSiteTowardFingers[3] = {0.03, 0.045, 0.06};
inline constexpr std::size_t kSites = 4;      // grasp sites tried, the hand placed at each
inline constexpr double kSiteSpacing = 0.02;  // apart on the object
inline constexpr double kPreGrasp = 0.08;     // approach distance along the palm normal
inline constexpr double kClosureStep = 0.04;  // closure search step, then bisection
inline constexpr double kOffGap = 0.01;       // a fingertip left off the object: at least this far
inline constexpr double kMostExtended = -1;   // closure of a finger opened past the open hand
inline constexpr std::size_t kPalmRegions[3] = {5, 6, 7};
inline const Vector3d kUp(0, 0, 1);

inline Vector3d horizontal(const Vector3d& v) {
  const Vector3d h(v.x(), v.y(), 0);
  return h.norm() > 1e-9 ? h.normalized() : Vector3d(1, 0, 0);
}

// A hand frame whose palm faces -`palm_out`, thumb side along `thumb`: the rig's frame has -z
// as the palm normal and the thumb along +y (right) or -y (left).
inline Eigen::Matrix3d hand_axes(HandSide side, const Vector3d& palm_out, const Vector3d& thumb) {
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

  void run(const std::vector<PlannedSegment>& segments, std::vector<FrameTruth>& frames);

  // Gives every hand segment its hand: the holder's while the object stays held, else its own,
  // the next stable grasp's, or `main`.
  static void resolve_hands(std::vector<PlannedSegment>& segments, HandSide main);

 private:
  Pose rest_pose(const Vector3d& at, double yaw) const;

  static HandSide side_of(const std::optional<std::string>& hand);

  Vector3d object_vertex(std::size_t i) const;

  // Whether any of `vertices` (of a mesh posed in the hand frame) is within `reach` of the
  // object's surface or inside it. Inside is tested on every 4th vertex only: the winding number
  // costs most of the generator's time, and a finger that has gone in has many vertices inside.
  bool touches(const std::vector<double>& hand, const std::vector<std::uint32_t>& vertices,
               const Pose& T_object_from_hand, double reach) const;

  // The smallest closure at which finger f touches the object (1 where it never does).
  double close_finger(const HandRig& rig, int f, const Pose& T_object_from_hand) const;

  // Up to kSites vertices where a hand coming from `toward_hand` (world) may take the object,
  // best first: normal facing the hand and near horizontal, 25-60 % of the height, at least
  // kSiteSpacing apart.
  std::vector<std::size_t> grasp_sites(const Vector3d& toward_hand);

  // Where the hand of `side` takes the object resting at world_.object: a site on the object's
  // side facing the hand, palm against it, thumb up, fingers closed until they touch.
  std::pair<Pose, Grip> plan_grasp(HandSide side);

  // Fingertip f's distance to the object, the hand posed as `hand` (V x 3, hand frame) holding
  // it as `grip` does; at most 3 cm.
  double fingertip_gap(const HandRig& rig, const std::vector<double>& hand, const Grip& grip,
                       int f) const;

  // Summed over the fingertips: each one's distance to the object at the grip's closure.
  double fingertip_gaps(const HandRig& rig, const Grip& grip) const;

  // The object points under the touching fingertips and the palm, for refitting.
  void anchor(const HandRig& rig, Grip& grip) const;

  // The object's pose in the hand that keeps the anchored points under the hand's regions.
  static Pose refit(const HandMesh& mesh, const Grip& grip);

  Pose palm_pivot(const HandRig& rig, const Grip& grip, const Eigen::Vector3d& axis,
                  double a) const;

  void idle_all(double drift_phase);

  Closure scaled(const Closure& c, const std::function<double(int)>& factor) const;

  void start_held(const std::string& hand);

  // `next`: the segment after `seg`, or null.
  std::function<void(double)> plan(const PlannedSegment& seg, const PlannedSegment* next);

  std::function<void(double)> plan_static();

  std::function<void(double)> plan_pick_up(HandSide side, double lift);

  // The object travels with the hand; with `set_down` (a release follows) the hand puts it
  // down upright at its new place by the end, so that the release only opens the hand.
  std::function<void(double)> plan_stable(bool set_down);

  // Sets the object down (unless it already rests upright on the table, put there by the stable
  // grasp before) `near`-`far` to a side at a new yaw, opens the fingers one by one, backs off
  // and returns to idle.
  std::function<void(double)> plan_release(double near, double far);

  std::function<void(double)> plan_regrasp();

  // A short push: picked up a little, set down close by, within one unstable segment.
  std::function<void(double)> plan_nudge(HandSide side);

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

}  // namespace copvk::synth::director
