#include "copvk/optim/solver/segment_energies.h"

#include <cmath>
#include <map>
#include <string>

#include "copvk/engine/error.h"
#include "copvk/optim/metrics/pose_metrics.h"

namespace copvk {
namespace {

std::array<float, 16> multiply(const std::array<float, 16>& a, const std::array<float, 16>& b) {
  std::array<float, 16> c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += double(a[4 * i + k]) * b[4 * k + j];
      c[4 * i + j] = float(sum);
    }
  return c;
}

}  // namespace

struct SegmentEnergies::Impl {
  ObjectMesh object;
  SilhouetteRenderer renderer;
  GeometryEnergies geometry;
  SegmentFrames segment;
  std::map<std::size_t, MaskTargets> targets;  // by K: every init renders against the T crops

  Impl(const Context& c, ObjectMesh o, const RenderSettings& render)
      : object(std::move(o)),
        renderer(c, object.vertices, object.faces, render),
        geometry(c, object.vertices, object.normals) {}

  void set_segment(SegmentFrames f) {
    const std::uint32_t T = f.frames;
    const std::size_t pixels = std::size_t(renderer.settings().width) * renderer.settings().height;
    if (T == 0) fail_input("segment energies: no frames (T = 0)");
    if (f.T_camera_from_frame.size() != T)
      fail_input("segment energies: " + std::to_string(f.T_camera_from_frame.size()) +
                 " camera poses; expected one per frame, " + std::to_string(T));
    if (f.crop_intrinsics.size() != T)
      fail_input("segment energies: " + std::to_string(f.crop_intrinsics.size()) +
                 " crop intrinsics; expected one per frame, " + std::to_string(T));
    if (f.labels.size() != T * pixels)
      fail_input("segment energies: " + std::to_string(f.labels.size()) +
                 " label pixels; expected T x " + std::to_string(renderer.settings().width) +
                 " x " + std::to_string(renderer.settings().height) + " = " +
                 std::to_string(T * pixels));
    if (f.hand) {
      if (f.hand->frames != T)
        fail_input("segment energies: the hand has " + std::to_string(f.hand->frames) +
                   " frames; the segment " + std::to_string(T));
      f.hand->frame_weights.resize(T);
      for (std::uint32_t t = 0; t < T; ++t) f.hand->frame_weights[t] = f.crop_intrinsics[t].fx;
      geometry.set_hand(*f.hand);
    }
    segment = std::move(f);
    targets.clear();
  }

  const MaskTargets& targets_for(std::size_t K) {
    auto it = targets.find(K);
    if (it != targets.end()) return it->second;
    std::vector<std::uint8_t> labels;
    labels.reserve(K * segment.labels.size());
    for (std::size_t k = 0; k < K; ++k)
      labels.insert(labels.end(), segment.labels.begin(), segment.labels.end());
    return targets.emplace(K, renderer.prepare_targets(labels)).first->second;
  }

  std::vector<View> views_of(std::span<const std::array<float, 16>> poses,
                             std::span<const float> scales) const {
    const std::uint32_t T = segment.frames;
    std::vector<View> views(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      views[i] = {multiply(segment.T_camera_from_frame[i % T], poses[i]), scales[i / T],
                  segment.crop_intrinsics[i % T]};
    return views;
  }

  void check(std::span<const std::array<float, 16>> poses, std::span<const float> scales) const {
    const std::uint32_t T = segment.frames;
    if (T == 0) fail_input("segment energies: set_segment() before evaluate()");
    const std::size_t K = scales.size();
    if (K == 0) fail_input("segment energies: no initialisations (K = 0)");
    if (poses.size() != K * T)
      fail_input("segment energies: " + std::to_string(poses.size()) +
                 " poses; expected K x T = " + std::to_string(K * T));
    for (std::size_t k = 0; k < K; ++k)
      if (!(std::isfinite(scales[k]) && scales[k] > 0))
        fail_input("segment energies: scale of init " + std::to_string(k) +
                   " must be a positive finite number");
  }

  std::vector<double> ious(std::span<const std::array<float, 16>> poses,
                           std::span<const float> scales) {
    check(poses, scales);
    const std::size_t pixels = std::size_t(renderer.settings().width) * renderer.settings().height;
    const std::vector<float> silhouettes = renderer.render(views_of(poses, scales));
    std::vector<double> out(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      out[i] = occlusion_aware_iou(
                   std::span(silhouettes).subspan(i * pixels, pixels),
                   std::span(segment.labels).subspan((i % segment.frames) * pixels, pixels))
                   .value_or(0.0);
    return out;
  }

  SegmentEvaluation evaluate(std::span<const std::array<float, 16>> poses,
                             std::span<const float> scales, const SegmentWeights& weights,
                             std::span<const std::array<float, 16>> geometry_poses) {
    check(poses, scales);
    const std::uint32_t T = segment.frames;
    const std::size_t K = scales.size(), V = object.vertices.size() / 3;
    const bool split = !geometry_poses.empty();
    if (split && geometry_poses.size() != poses.size())
      fail_input("segment energies: " + std::to_string(geometry_poses.size()) +
                 " geometry poses; expected K x T = " + std::to_string(poses.size()));

    SegmentEvaluation out;
    out.mask.assign(K, 0.0);
    out.stable_grasp.assign(K, 0.0);
    out.push.assign(K, 0.0);
    out.pull.assign(K, 0.0);
    out.mask_per_view.assign(K * T, 0.0f);
    // Per posed vertex, in the poses' frame: the mask's and, where they share the poses, the
    // geometric terms'.
    std::vector<float> grad(K * T * V * 3, 0.0f), geometry_grad;
    GeometryResult geo;
    const bool geometric = segment.hand && (weights.geometry.stable_grasp ||
                                            weights.geometry.push || weights.geometry.pull);
    if (geometric) {
      geo = geometry.evaluate(split ? geometry_poses : poses, scales, weights.geometry);
      (split ? geometry_grad : grad) = std::move(geo.grad_vertices);
      out.stable_grasp = geo.stable_grasp;
      out.push = geo.push;
      out.pull = geo.pull;
    }
    if (weights.mask) {
      const auto mask =
          renderer.mask_loss(views_of(poses, scales), targets_for(K), MaskLossKind::Normalized);
      for (std::size_t i = 0; i < K * T; ++i) {
        out.mask_per_view[i] = mask.loss[i];
        out.mask[i / T] += mask.loss[i];
        add_camera_gradients(segment.T_camera_from_frame[i % T],
                             std::span(mask.grad_vertices).subspan(i * V * 3, V * 3),
                             std::span(grad).subspan(i * V * 3, V * 3));
      }
    }
    const std::vector<float> pose_scales = per_pose_scales(scales, T);
    if (split) {
      out.grad = chain_to_poses(object.vertices, object.normals, poses, pose_scales, grad);
      if (geometric)
        out.geometry_grad = chain_to_poses(object.vertices, object.normals, geometry_poses,
                                           pose_scales, geometry_grad, geo.grad_normals);
      else
        out.geometry_grad.assign(K * T, PoseGradient{});
    } else {
      out.grad = chain_to_poses(object.vertices, object.normals, poses, pose_scales, grad,
                                geo.grad_normals);
    }
    out.total.resize(K);
    for (std::size_t k = 0; k < K; ++k)
      out.total[k] = out.mask[k] + out.stable_grasp[k] + out.push[k] + out.pull[k];
    return out;
  }

  static std::vector<float> per_pose_scales(std::span<const float> scales, std::uint32_t T) {
    std::vector<float> s;
    s.reserve(scales.size() * T);
    for (float x : scales) s.insert(s.end(), T, x);
    return s;
  }
};

SegmentEnergies::SegmentEnergies(const Context& context, ObjectMesh object,
                                 const RenderSettings& render)
    : impl_(std::make_unique<Impl>(context, std::move(object), render)) {}
SegmentEnergies::~SegmentEnergies() = default;

void SegmentEnergies::set_segment(SegmentFrames frames) { impl_->set_segment(std::move(frames)); }

std::uint32_t SegmentEnergies::frames() const { return impl_->segment.frames; }

void SegmentEnergies::set_sigma(float sigma_px) { impl_->renderer.set_sigma(sigma_px); }

std::vector<double> SegmentEnergies::ious(std::span<const std::array<float, 16>> poses,
                                          std::span<const float> scales) {
  return impl_->ious(poses, scales);
}

SegmentEvaluation SegmentEnergies::evaluate(std::span<const std::array<float, 16>> poses,
                                            std::span<const float> scales,
                                            const SegmentWeights& weights,
                                            std::span<const std::array<float, 16>> geometry_poses) {
  return impl_->evaluate(poses, scales, weights, geometry_poses);
}

}  // namespace copvk
