#include "cop/initialisations.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "hit/eigen_pose.h"

namespace copvk::cop {
namespace {

constexpr double kFallbackDepth = 0.5;  // metres, SPEC.md
constexpr double kMinRaySpread = 2 * std::numbers::pi / 180;

Eigen::Isometry3d world_from_camera(const hit::Bundle& b, std::size_t i) {
  return hit::isometry(*b.frames[i].T_world_from_camera);
}

}  // namespace

Eigen::Vector3d triangulate_mask_rays(const hit::Bundle& b, const SegmentInput& in) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero(), mean_centre = Eigen::Vector3d::Zero(),
                  mean_direction = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  for (std::size_t t = 0; t < in.frames.size(); ++t) {
    const hit::Camera& cam = b.frames[in.frames[t]].camera;
    const Eigen::Isometry3d W = world_from_camera(b, in.frames[t]);
    const Eigen::Vector2d& c = in.mask_centroids[t];
    const Eigen::Vector3d d =
        (W.linear() * Eigen::Vector3d((c.x() - cam.cx) / cam.fx, (c.y() - cam.cy) / cam.fy, 1))
            .normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    rhs += P * W.translation();
    mean_centre += W.translation();
    mean_direction += d;
    rays.emplace_back(W.translation(), d);
  }
  mean_centre /= double(rays.size());
  const Eigen::Vector3d fallback = mean_centre + kFallbackDepth * mean_direction.normalized();
  // A's smallest eigenvalue is about n sin^2 of the rays' angular spread.
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A).eigenvalues()[0];
  if (!(smallest > double(rays.size()) * std::pow(std::sin(kMinRaySpread), 2) / 2)) return fallback;
  const Eigen::Vector3d p = A.ldlt().solve(rhs);
  for (const auto& [centre, direction] : rays)
    if ((p - centre).dot(direction) <= 0) return fallback;
  return p;
}

std::vector<SegmentStart> static_starts(const hit::Bundle& b, const SegmentInput& in,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t count) {
  const Eigen::Vector3d at = triangulate_mask_rays(b, in);
  std::vector<SegmentStart> out;
  for (std::size_t i = 0; i < count; ++i) {
    SegmentStart s;
    s.T_frame_from_object.linear() =
        Eigen::AngleAxisd(2 * std::numbers::pi * double(i) / double(count),
                          Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    s.T_frame_from_object.translation() =
        at - s.T_frame_from_object.linear() * (scale * object_centre);
    s.scale = scale;
    s.source = "yaw " + std::to_string(i);
    out.push_back(s);
  }
  return out;
}

Eigen::Vector3d palm_centre(const SegmentInput& in) {
  const HandContacts& h = *in.energies.hand;
  const std::uint32_t first = h.region_offsets[h.fingertip_regions], C = h.contacts();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::uint32_t t = 0; t < h.frames; ++t)
    for (std::uint32_t c = first; c < C; ++c, ++n)
      sum += Eigen::Vector3d(h.positions[(t * C + c) * 3], h.positions[(t * C + c) * 3 + 1],
                             h.positions[(t * C + c) * 3 + 2]);
  return n ? Eigen::Vector3d(sum / double(n)) : Eigen::Vector3d::Zero();
}

std::vector<SegmentStart> stable_starts(const GraspPriors* priors, const std::string& category,
                                        const std::string& hand, const SegmentInput& in,
                                        const Eigen::Vector3d& object_centre, double scale) {
  std::optional<std::vector<GraspPrior>> found;
  if (priors) found = find_grasp_priors(*priors, category, hand);
  const std::vector<GraspPrior> poses =
      found ? *found : fallback_grasps(scale * object_centre, palm_centre(in));
  std::vector<SegmentStart> out;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SegmentStart s;
    s.T_frame_from_object.linear() = poses[i].pose.rotation;
    s.T_frame_from_object.translation() = poses[i].pose.translation;
    s.scale = scale;
    s.source = (found ? "prior " : "spread ") + std::to_string(i);
    out.push_back(s);
  }
  return out;
}

std::vector<SegmentStart> unstable_starts(double scale) {
  SegmentStart s;
  s.scale = scale;
  s.source = "identity";
  return {s};
}

SegmentStart propagated_start(const hit::Bundle& b, std::size_t from, const SegmentInput& from_in,
                              const std::vector<Eigen::Isometry3d>& poses, double scale,
                              std::size_t to, const SegmentInput& to_in, bool at_rest) {
  const hit::Segment& fs = b.segments[from];
  // The solved frame nearest the other segment, and the other segment's frame nearest that.
  const std::size_t edge = to > from ? fs.last_index : fs.first_index;
  const std::size_t t_from = nearest_frame(from_in.frames, edge);
  const std::size_t f = from_in.frames[t_from];
  const std::size_t t_to = nearest_frame(to_in.frames, f);
  const std::size_t g = to_in.frames[t_to];
  const Eigen::Isometry3d camera_from_object = from_in.camera_from_frame[t_from] * poses[t_from];
  // T_camera_from_object at the other segment's frame h, the object not having moved.
  const auto at_frame = [&](std::size_t h) {
    return at_rest_in_frame(b, camera_from_object, f, h);
  };
  SegmentStart s;
  s.T_frame_from_object = to_in.camera_from_frame[t_to].inverse() * at_frame(g);
  // Next to a resting object the hand reaches, grips and lets go while the object stays put
  // until it is lifted: it starts where the static segment has it in every frame, not moving
  // with the hand as it would if the transition frame's T_hand_from_object were kept.
  const bool rests = at_rest && fs.type == hit::SegmentType::Static &&
                     b.segments[to].type == hit::SegmentType::Unstable &&
                     std::all_of(to_in.frames.begin(), to_in.frames.end(),
                                 [&](std::size_t h) { return b.frames[h].T_world_from_camera; });
  if (rests)
    for (std::size_t t = 0; t < to_in.frames.size(); ++t)
      s.per_frame.push_back(to_in.camera_from_frame[t].inverse() * at_frame(to_in.frames[t]));
  s.scale = scale;
  s.source = "propagated from segment " + std::to_string(from) + " (" +
             hit::segment_type_name(fs.type) + ")" + (rests ? ", at rest" : "");
  return s;
}

}  // namespace copvk::cop
