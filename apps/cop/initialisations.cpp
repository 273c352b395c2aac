#include "copvk/cop/initialisations.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cop/eigen_pose.h"
#include "copvk/optim/geometry/resting_poses.h"
#include "copvk/optim/hands/palm_frame.h"
#include "copvk/optim/solver/grasp_priors.h"

namespace copvk::cop {
namespace {

constexpr double kFallbackDepth = 0.5;  // metres (docs/method.md, "Poses, optimiser and starts")
constexpr double kMinRaySpread = 2 * std::numbers::pi / 180;
constexpr double kZUpAngle = 10 * std::numbers::pi / 180;

Eigen::Vector3d world_up(const Timeline& b) {
  const auto up = world_up_or_z(b);
  return {up[0], up[1], up[2]};
}

Eigen::Isometry3d world_from_camera(const Timeline& b, std::size_t i) {
  return isometry(*b.frames[i].T_world_from_camera);
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain; the points are reordered.
double convex_hull_area(std::vector<Eigen::Vector2d>& p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  double area = 0;
  for (std::size_t i = 0; i + 1 < k; ++i)
    area += hull[i].x() * hull[i + 1].y() - hull[i + 1].x() * hull[i].y();
  return std::abs(area) / 2;
}

}  // namespace

double mean_silhouette_area(std::span<const float> vertices) {
  const std::size_t n = vertices.size() / 3, directions = 64;
  if (n < 3) return 0;
  double sum = 0;
  std::vector<Eigen::Vector2d> points(n);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (std::size_t d = 0; d < directions; ++d) {
    const double z = 1 - (2 * double(d) + 1) / double(directions), r = std::sqrt(1 - z * z);
    const Eigen::Vector3d g(r * std::cos(golden * double(d)), r * std::sin(golden * double(d)), z);
    const Eigen::Vector3d u = g.unitOrthogonal(), w = g.cross(u);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
      points[i] = {p.dot(u), p.dot(w)};
    }
    sum += convex_hull_area(points);
  }
  return sum / double(directions);
}

Eigen::Vector3d triangulate_mask_rays(const Timeline& b, const SegmentInput& in,
                                      double silhouette_area) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero(), mean_centre = Eigen::Vector3d::Zero(),
                  mean_direction = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  for (std::size_t t = 0; t < in.frames.size(); ++t) {
    const Camera& cam = b.frames[in.frames[t]].camera;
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
  double depth = kFallbackDepth;
  const auto largest = std::max_element(in.mask_pixels.begin(), in.mask_pixels.end());
  if (silhouette_area > 0 && largest != in.mask_pixels.end() && *largest > 0) {
    const Camera& cam = b.frames[in.frames[std::size_t(largest - in.mask_pixels.begin())]].camera;
    depth = std::sqrt(cam.fx * cam.fy * silhouette_area / double(*largest));
  }
  const Eigen::Vector3d fallback = mean_centre + depth * mean_direction.normalized();
  // A's smallest eigenvalue is about n sin^2 of the rays' angular spread.
  const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A).eigenvalues()[0];
  if (!(smallest > double(rays.size()) * std::pow(std::sin(kMinRaySpread), 2) / 2)) return fallback;
  const Eigen::Vector3d p = A.ldlt().solve(rhs);
  for (const auto& [centre, direction] : rays)
    if ((p - centre).dot(direction) <= 0) return fallback;
  return p;
}

std::vector<RestingOrientation> resting_orientations(const Timeline& b,
                                                     std::span<const float> vertices,
                                                     std::span<const std::uint32_t> faces,
                                                     StaticStarts mode, double min_probability,
                                                     std::size_t max_poses) {
  const Eigen::Vector3d up = world_up(b);
  const auto standing = [&](const Eigen::Vector3d& down, double p, std::string name) {
    return RestingOrientation{
        Eigen::Quaterniond::FromTwoVectors(down.normalized(), -up).toRotationMatrix(), p,
        std::move(name), down.normalized()};
  };
  if (mode == StaticStarts::Paper) return {standing(-Eigen::Vector3d::UnitZ(), 1, "z up")};
  if (b.object.up) {
    const auto& u = *b.object.up;
    return {standing(-Eigen::Vector3d(u[0], u[1], u[2]), 1, "object.up")};
  }
  std::vector<RestingOrientation> out;
  for (const RestingPose& p : resting_poses(vertices, faces)) {
    if (out.size() == max_poses) break;
    if (!out.empty() && p.probability < min_probability) continue;
    char name[80];
    std::snprintf(name, sizeof name, "resting face %zu (stability %.3f, p %.2f)", out.size(),
                  p.stability, p.probability);
    out.push_back(standing(p.down, p.probability, name));
  }
  return out;
}

std::vector<SegmentStart> static_starts(const Timeline& b, const SegmentInput& in,
                                        const std::vector<RestingOrientation>& orientations,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t yaws, double silhouette_area) {
  const Eigen::Vector3d at = triangulate_mask_rays(b, in, silhouette_area);
  const Eigen::Vector3d up = world_up(b);
  std::vector<SegmentStart> out;
  for (std::size_t r = 0; r < orientations.size(); ++r)
    for (std::size_t i = 0; i < yaws; ++i) {
      const RestingOrientation& o = orientations[r];
      SegmentStart s;
      const bool mesh_z_up = -o.down.z() > std::cos(kZUpAngle);
      s.preference = mesh_z_up ? 1 : -int(r);
      s.T_frame_from_object.linear() =
          Eigen::AngleAxisd(2 * std::numbers::pi * double(i) / double(yaws), up) * o.rotation;
      s.T_frame_from_object.translation() =
          at - s.T_frame_from_object.linear() * (scale * object_centre);
      s.scale = scale;
      s.source = o.name + ", yaw " + std::to_string(i);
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

std::optional<Eigen::Isometry3d> segment_palm_frame(const HandContacts& h) {
  const std::size_t C = h.contacts();
  Eigen::Matrix3d rotations = Eigen::Matrix3d::Zero();
  Eigen::Vector3d origins = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::uint32_t t = 0; t < h.frames; ++t)
    if (const auto f = palm_frame(std::span(h.positions).subspan(t * C * 3, C * 3),
                                  std::span(h.normals).subspan(t * C * 3, C * 3), h.region_offsets,
                                  h.fingertip_regions)) {
      rotations += f->linear();
      origins += f->translation();
      ++n;
    }
  if (n == 0) return std::nullopt;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = nearest_rotation(rotations);
  out.translation() = origins / double(n);
  return out;
}

std::vector<SegmentStart> stable_starts(const GraspPriors* priors, const std::string& category,
                                        const std::string& hand, const SegmentInput& in,
                                        const Eigen::Vector3d& object_centre, double scale,
                                        std::size_t spread) {
  std::optional<std::vector<GraspPrior>> found;
  if (priors) found = find_grasp_priors(*priors, category, hand);
  Eigen::Isometry3d hand_from_prior = Eigen::Isometry3d::Identity();
  if (found && priors->frame == PriorFrame::Palm) {
    const auto palm = segment_palm_frame(*in.energies.hand);
    if (palm)
      hand_from_prior = *palm;
    else
      found.reset();  // no palm to place them on: the spread instead
  }
  const std::vector<GraspPrior> poses =
      found ? *found : fallback_grasps(scale * object_centre, palm_centre(in), spread);
  std::vector<SegmentStart> out;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SegmentStart s;
    s.T_frame_from_object.linear() = poses[i].pose.rotation;
    s.T_frame_from_object.translation() = poses[i].pose.translation;
    if (found) s.T_frame_from_object = hand_from_prior * s.T_frame_from_object;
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

SegmentStart propagated_start(const Timeline& b, std::size_t from, const SegmentInput& from_in,
                              const std::vector<Eigen::Isometry3d>& poses, double scale,
                              std::size_t to, const SegmentInput& to_in, bool at_rest) {
  const Segment& fs = b.segments[from];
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
  const bool rests = at_rest && fs.type == SegmentType::Static &&
                     b.segments[to].type == SegmentType::Unstable &&
                     std::all_of(to_in.frames.begin(), to_in.frames.end(),
                                 [&](std::size_t h) { return b.frames[h].T_world_from_camera; });
  if (rests)
    for (std::size_t t = 0; t < to_in.frames.size(); ++t)
      s.per_frame.push_back(to_in.camera_from_frame[t].inverse() * at_frame(to_in.frames[t]));
  s.scale = scale;
  s.preference = b.segments[to].type == SegmentType::Static ? 0 : 1;
  s.source = "propagated from segment " + std::to_string(from) + " (" + segment_type_name(fs.type) +
             ")" + (rests ? ", at rest" : "");
  return s;
}

}  // namespace copvk::cop
