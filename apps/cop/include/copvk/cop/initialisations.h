#pragma once
// The initialisations of each segment type (docs/method.md, "Poses, optimiser and starts") and
// the propagated one that carries a solved segment's pose into the next (docs/method.md,
// "Propagation").
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "copvk/cop/grasp_prior_sets.h"
#include "copvk/cop/segment_input.h"
#include "copvk/cop/timeline.h"
#include "copvk/optim/solver/segment_solver.h"

namespace copvk::cop {

// The mean area of the object's silhouette over view directions (the convex hull's projection
// onto 64 planes), in the mesh's units squared.
double mean_silhouette_area(std::span<const float> vertices);

// Where the rays through the static frames' mask centroids meet (least squares, world frame).
// When they are too close to parallel (under 2 degrees apart) or meet behind a camera: along
// the mean ray from the mean camera centre, at the depth where an object of `silhouette_area`
// (m^2; mean_silhouette_area) covers as many pixels as the largest of the masks, or 0.5 m
// (the paper's; docs/method.md, "Poses, optimiser and starts") where silhouette_area is 0.
Eigen::Vector3d triangulate_mask_rays(const Timeline& timeline, const SegmentInput& input,
                                      double silhouette_area = 0);

// How static segments start: the object on each of its likely resting faces (from the mesh,
// whatever its frame), its depth from the masks' size where the rays do not triangulate; or
// the paper's way (docs/method.md, "Poses, optimiser and starts"): upright with its z axis
// along the world's (which assumes a z-up mesh), 0.5 m away where the rays do not triangulate.
enum class StaticStarts { Resting, Paper };

// An orientation R_world_from_object the object may rest in, up to a turn about the world's up.
struct RestingOrientation {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double probability = 1;  // quasi-static (optim/geometry/resting_poses.h); 1 where declared
  std::string name;        // "resting face 0 (p 0.41)", "object.up", "z up"
  Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();  // mesh frame, unit: toward the plane
};

// The orientations static segments start from, most likely first. Resting: the face
// object.up declares where the bundle has it, else the mesh's most stable resting poses of
// probability at least `min_probability` (at most `max_poses`; the most stable always; a slim
// bottle dropped at random stands upright 2 % of the time), each turned so that
// its face lies on a plane normal to the world's up. Paper: the mesh's z axis along world up.
std::vector<RestingOrientation> resting_orientations(
    const Timeline& timeline, std::span<const float> vertices, std::span<const std::uint32_t> faces,
    StaticStarts mode, double min_probability = 0.005, std::size_t max_poses = 4);

// Static: each orientation at `yaws` turns 2 pi i / yaws about the world's up, the object's
// centre at the triangulated point (triangulate_mask_rays with `silhouette_area`). Where the
// masks cannot choose (cop::choose_start), the mesh's own z up wins (the CAD convention of
// EPIC-HIT's templates, the paper's assumption; docs/method.md, "Poses, optimiser and
// starts"), then the steadier face.
std::vector<SegmentStart> static_starts(const Timeline& timeline, const SegmentInput& input,
                                        const std::vector<RestingOrientation>& orientations,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t yaws, double silhouette_area = 0);

// The centre of the hand's palm regions (those after the fingertips) in the hand frame, mean
// over the segment's frames.
Eigen::Vector3d palm_centre(const SegmentInput& input);

// The hand's palm frame (copvk/optim/hands/palm_frame.h) over a hand segment's frames,
// T_hand_from_palm: the chordal mean of the frames' rotations and the mean of their origins;
// nullopt where no frame's regions define one.
std::optional<Eigen::Isometry3d> segment_palm_frame(const HandContacts& hand);

// Stable grasps: the priors for (category, hand) where `priors` has them (in the palm frame,
// moved into the segment's hand frame through segment_palm_frame), else `spread` rotations
// spread over SO(3) with the object's centre at the palm centre.
std::vector<SegmentStart> stable_starts(const GraspPriors* priors, const std::string& category,
                                        const std::string& hand, const SegmentInput& input,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t spread);

// Unstable contact: the identity T_hand_from_object.
std::vector<SegmentStart> unstable_starts(double scale);

// A solved segment's pose at the frame nearest `to`, as T_to_frame_from_object of `to` at its
// valid frame nearest to that one (through the world frame where both frames have camera
// poses, else assuming the two frames' cameras coincide). With `at_rest`, from a static
// segment into an unstable one whose frames all have camera poses, every frame of `to` gets its
// own start: the object where the static segment left it in the world. `poses`: the solved
// segment's T T_frame_from_object at `from_input.frames`. Into a hand segment it is preferred
// over the segment's own starts where the masks cannot choose (cop::choose_start): it agrees
// with the neighbour.
SegmentStart propagated_start(const Timeline& timeline, std::size_t from,
                              const SegmentInput& from_input,
                              const std::vector<Eigen::Isometry3d>& poses, double scale,
                              std::size_t to, const SegmentInput& to_input, bool at_rest = true);

}  // namespace copvk::cop
