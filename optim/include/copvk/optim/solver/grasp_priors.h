#pragma once
// Object-in-hand priors that initialise stable grasps (docs/method.md, "Poses, optimiser and
// starts"): ground-truth T_hand_from_object clustered by k-means on axis-angle, as the authors
// did, and, for categories without priors, rotations spread evenly over SO(3).
#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

namespace copvk {

// T_hand_from_object: the object's pose in the hand's frame, metres.
struct ObjectInHand {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

struct GraspPrior {
  ObjectInHand pose;
  std::size_t members = 0;  // samples in its cluster; 0 for a fallback prior
};

// The rotation nearest m in the Frobenius norm (a sum of rotations: their chordal mean).
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// The geodesic angle between two rotations, radians in [0, pi].
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// k-means (Lloyd) of the samples' rotation vectors (log map, angle in [0, pi]) into
// min(k, distinct rotations) clusters, largest first (ties: the cluster holding the earlier
// sample first). The wrap at pi: a rotation by angle a about u is also the rotation by
// 2 pi - a about -u, so a sample's distance to a centroid is the smaller of the two vectors'
// and the centroid averages the nearer one, then is wrapped back into the ball of radius pi.
// Initialised by k-means++ from a fixed-seed SplitMix64 stream, 8 restarts, the lowest sum of
// squared distances kept; each run stops when no assignment changes or after 100 iterations.
// A prior's rotation is the chordal mean of its members (their mean matrix projected onto
// SO(3)), which does not depend on which vector a member near pi was given nor on the log
// map's distortion far from the identity; its translation is the members' mean.
std::vector<GraspPrior> cluster_grasps(std::span<const ObjectInHand> samples, std::size_t k = 10);

// n rotations spread over SO(3): the identity and greedy max-min picks from 4,096
// super-Fibonacci rotations (Alexa, CVPR 2022), then moved apart by gradient steps on
// sum (q_i . q_j)^(2p) over pairs of their quaternions, p doubling from 4 to 256, keeping the
// configuration whose closest pair is farthest apart. Deterministic.
std::vector<Eigen::Matrix3d> so3_spread(std::size_t n);

// For categories without priors: the rotations of so3_spread(n), each translated so that the
// object's centre (object frame, e.g. its bounding-box centre) lies at the palm centre (hand
// frame).
std::vector<GraspPrior> fallback_grasps(const Eigen::Vector3d& object_centre,
                                        const Eigen::Vector3d& palm_centre, std::size_t n = 10);

}  // namespace copvk
