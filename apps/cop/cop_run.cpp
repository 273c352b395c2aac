#include "copvk/cop/cop_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>

#include "cop/eigen_pose.h"
#include "cop/tracked_start.h"
#include "copvk/cop/initialisations.h"
#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/geometry/mesh_simplification.h"

namespace copvk::cop {
namespace {

struct ObjectModel {
  ObjectMesh mesh;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the bounding box, metres
  double silhouette_area = 0;                        // mean, m^2
};

ObjectModel object_model(const Timeline& b) {
  ObjectModel o;
  o.mesh.vertices = b.object.vertices;
  o.mesh.faces = b.object.faces;
  o.mesh.normals = angle_weighted_normals(o.mesh.vertices, o.mesh.faces);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  for (std::size_t i = 0; i < o.mesh.vertices.size(); i += 3) {
    const Eigen::Vector3d p(o.mesh.vertices[i], o.mesh.vertices[i + 1], o.mesh.vertices[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  o.centre = (lo + hi) / 2;
  o.silhouette_area = mean_silhouette_area(o.mesh.vertices);
  return o;
}

bool propagates(Method m) { return m == Method::Cop; }

// Mean IoUs closer than this fit the masks equally well: masks a pixel off at the contour move
// an IoU by about that much. Over hitbench's 27 timelines at the paper's settings
// (docs/method.md, "Poses, optimiser and starts"), choosing by preference within 0.01 (the
// starts' recorded IoUs and ADDs of 6a92747) would find 100 / 97.2 / 96.6 % of the static /
// unstable / stable segments against 97.1 / 94.4 / 89.7 % by IoU alone; within 0.005, 97.1 /
// 97.2 / 89.7.
constexpr double kIouTie = 0.01;

// (R / 256)^2: the blur is given at R = 256 and kept the same fraction of the crop.
float blur_scale(const CopSettings& c) {
  return float(c.render_size * c.render_size) / (256.0f * 256.0f);
}

SolverSettings solver_settings(const CopSettings& c, SegmentType type, bool scale,
                               const SegmentInput& input, const VertexMoments& moments) {
  SolverSettings s;
  s.sigma_start = c.sigma_start_256 * blur_scale(c);
  s.sigma_end = c.sigma_end_256 * blur_scale(c);
  s.prune_after = int(c.prune_fraction * c.iterations);
  s.keep = c.keep;
  s.iterations = c.iterations;
  s.adam.learning_rate = c.learning_rate;
  s.optimise_scale = scale;
  const bool hand = type != SegmentType::Static;
  GeometryTerms& g = s.weights.geometry;
  g.stable_grasp = hand && c.method != Method::Dynamic && c.method != Method::Homan &&
                   (type == SegmentType::Stable || c.unstable_sg);
  const bool corrected =
      c.correct_hand && g.stable_grasp && type == SegmentType::Stable && c.method != Method::Rigid;
  s.layout = c.method == Method::Homan            ? PoseLayout::PerFrame
             : !hand || c.method == Method::Rigid ? PoseLayout::Shared
             : corrected                          ? PoseLayout::CorrectedHand
                                                  : PoseLayout::PerFrame;
  s.correction = c.hand_prior;
  if (c.method == Method::Homan)
    s.smoothness = TemporalSmoothness{c.lambda_smooth, moments, input.camera_from_frame};
  g.stable_grasp_weight = c.lambda_sg;
  g.physical_weight = type == SegmentType::Unstable && c.lambda_phys_unstable
                          ? *c.lambda_phys_unstable
                          : c.lambda_phys;
  g.push = g.pull = hand && g.physical_weight > 0;
  const double reach = type == SegmentType::Unstable ? c.pull_reach_unstable
                       : type == SegmentType::Stable ? c.pull_reach_stable
                                                     : 0;
  if (reach > 0) g.pull_reach = float(reach);
  return s;
}

MaskFitSettings mask_fit_settings(const CopSettings& c) {
  MaskFitSettings m;
  m.iterations = c.mask_fit_iterations;
  m.adam.learning_rate = c.learning_rate;
  m.sigma_start = c.sigma_start_256 * blur_scale(c);
  m.sigma_end = c.sigma_end_256 * blur_scale(c);
  return m;
}

// The static segment beyond an unstable neighbour of stable grasp `to` on the side `step`
// (-1 before, +1 after), where there is one.
std::optional<std::size_t> static_beyond_unstable(const Timeline& b, std::size_t to, int step) {
  const long u = long(to) + step, s = long(to) + 2 * step;
  if (s < 0 || s >= long(b.segments.size())) return std::nullopt;
  if (b.segments[std::size_t(u)].type != SegmentType::Unstable ||
      b.segments[std::size_t(s)].type != SegmentType::Static)
    return std::nullopt;
  return std::size_t(s);
}

std::string describe(const Segment& s, std::size_t index) {
  return "segment " + std::to_string(index) + " (" + segment_type_name(s.type) + " " +
         std::to_string(s.first) + "-" + std::to_string(s.last) + ")";
}

constexpr std::pair<Method, const char*> kMethodNames[] = {{Method::Cop, "cop"},
                                                           {Method::CopNoProp, "cop-noprop"},
                                                           {Method::Dynamic, "dynamic"},
                                                           {Method::Rigid, "rigid"},
                                                           {Method::Homan, "homan"}};

}  // namespace

const char* method_name(Method method) {
  for (const auto& [m, name] : kMethodNames)
    if (m == method) return name;
  return "?";
}

std::optional<Method> method_from_name(const std::string& name) {
  for (const auto& [m, n] : kMethodNames)
    if (name == n) return m;
  return std::nullopt;
}

std::string method_names() {
  std::string out;
  const std::size_t n = std::size(kMethodNames);
  for (std::size_t i = 0; i < n; ++i)
    out += std::string(i == 0 ? "" : i + 1 == n ? " or " : ", ") + kMethodNames[i].second;
  return out;
}

int coarse_render_size(const CopSettings& c) {
  return c.coarse_render_size < 0 ? c.render_size / 2 : c.coarse_render_size;
}

std::vector<PoseSample> pose_samples(const CopResult& r) {
  std::vector<PoseSample> out;
  for (std::size_t si = 0; si < r.segments.size(); ++si) {
    const SolvedSegment& s = r.segments[si];
    const SolvedStart& best = s.starts[s.chosen];
    for (std::size_t t = 0; t < s.input.frames.size(); ++t)
      out.push_back({s.input.frames[t], si, matrix4(s.input.camera_from_frame[t] * best.poses[t]),
                     best.scale});
  }
  for (const TrackedFrame& f : r.unseen_hand)
    out.push_back({f.fit.pose.frame_index, f.segment, matrix4(f.fit.pose.T_camera_from_object),
                   f.fit.pose.scale, true});
  return out;
}

std::size_t choose_start(const SolvedSegment& s, Select select, std::string& reason) {
  std::optional<std::size_t> best;
  for (bool finished : {true, false}) {
    for (std::size_t i = 0; i < s.starts.size(); ++i) {
      const SolvedStart& st = s.starts[i];
      if (st.diverged || st.dropped == finished) continue;
      const bool better = !best || (select == Select::Iou ? st.iou > s.starts[*best].iou
                                                          : st.mask < s.starts[*best].mask);
      if (better) best = i;
    }
    if (best) break;
  }
  if (!best) throw Error(ErrorKind::Numerical, "every initialisation diverged");
  // An upright and an upside-down mug can fit the masks to within 0.001 IoU, a prior and the
  // pose carried from the neighbour to within 0.005: between results that close, the start's
  // preference decides, then the smaller correction of the hand estimate (a grasp that fits
  // only by moving the hand further is the less likely).
  const std::size_t top = *best;
  if (select == Select::Iou)
    for (std::size_t i = 0; i < s.starts.size(); ++i) {
      const SolvedStart& st = s.starts[i];
      if (st.diverged || st.dropped != s.starts[top].dropped ||
          st.iou < s.starts[top].iou - kIouTie)
        continue;
      const SolvedStart& b = s.starts[*best];
      if (st.preference > b.preference ||
          (st.preference == b.preference && st.hand_prior < b.hand_prior))
        best = i;
    }
  char text[128];
  if (select == Select::Iou && *best != top)
    std::snprintf(text, sizeof text, "mean IoU %.3f, within %.3f of the highest (%.3f), %s",
                  s.starts[*best].iou, kIouTie, s.starts[top].iou,
                  s.starts[*best].preference > s.starts[top].preference
                      ? "from a preferred start"
                      : "with a smaller correction of the hand");
  else if (select == Select::Iou)
    std::snprintf(text, sizeof text, "highest mean IoU (%.3f)", s.starts[*best].iou);
  else
    std::snprintf(text, sizeof text, "lowest E_mask (%.4g)", s.starts[*best].mask);
  reason = text;
  return *best;
}

std::vector<std::size_t> visiting_order(const Timeline& b, Method method, Order order) {
  const std::size_t N = b.segments.size();
  std::vector<std::size_t> out;
  if (!propagates(method) || order == Order::Forward) {
    for (std::size_t i = 0; i < N; ++i) out.push_back(i);
    return out;
  }
  std::size_t start = 0, longest = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const auto& s = b.segments[i];
    const std::size_t length = s.last_index - s.first_index + 1;
    if (s.type == SegmentType::Static && length > longest) {
      longest = length;
      start = i;
    }
  }
  for (std::size_t i = start + 1; i-- > 0;) out.push_back(i);
  for (std::size_t i = 1; i < N; ++i) out.push_back(i);
  for (std::size_t i = N - 1; i-- > start;) out.push_back(i);
  return out;
}

CopResult run_cop(const Context& context, const Timeline& b, const CopSettings& c,
                  const std::function<void(const CopProgress&)>& on_step) {
  check_timeline(b);
  if (c.frames == 0 || c.frames > GeometryEnergies::kMaxFrames)
    fail_input("CopSettings::frames is " + std::to_string(c.frames) + ": expected 1 to " +
               std::to_string(GeometryEnergies::kMaxFrames) + " frames per segment");
  const ObjectModel object = object_model(b);
  RenderSettings render;
  render.width = render.height = std::uint32_t(c.render_size);
  render.sigma_px = c.sigma_start_256 * blur_scale(c);
  const VertexMoments moments = vertex_moments(object.mesh.vertices);
  SegmentEnergies energies(context, object.mesh, render);
  std::optional<SegmentEnergies> coarse_energies;
  CoarseStage coarse;
  CopResult result;
  const int coarse_size = coarse_render_size(c);
  if (coarse_size > 0) {
    if (coarse_size >= c.render_size)
      fail_input("the coarse render size " + std::to_string(coarse_size) +
                 " must be below the render size " + std::to_string(c.render_size));
    RenderSettings coarse_render = render;
    coarse_render.width = coarse_render.height = std::uint32_t(coarse_size);
    const SimplifiedMesh coarse_mesh =
        simplified_mesh(object.mesh, c.coarse_mesh_fraction, c.coarse_mesh_error);
    result.coarse_faces = coarse_mesh.mesh.faces.size() / 3;
    result.coarse_vertices = coarse_mesh.mesh.vertices.size() / 3;
    result.coarse_mesh_error = coarse_mesh.error;
    coarse_energies.emplace(context, coarse_mesh.mesh, coarse_render);
    coarse.energies = &*coarse_energies;
    coarse.steps = int(c.coarse_fraction * c.iterations);
    coarse.geometry_scale = float(c.render_size) / float(coarse_size);
    coarse.sigma_scale = 1 / (coarse.geometry_scale * coarse.geometry_scale);
  }

  result.scale_optimised =
      c.scale == ScaleMode::Optimise || (c.scale == ScaleMode::Auto && !b.object.is_instance);
  if (std::any_of(b.segments.begin(), b.segments.end(),
                  [](const Segment& s) { return s.type == SegmentType::Static; }))
    result.resting =
        resting_orientations(b, object.mesh.vertices, object.mesh.faces, c.static_starts);
  result.visits = visiting_order(b, c.method, c.order);
  result.iterations = c.iterations;
  result.segments.resize(b.segments.size());
  for (std::size_t i = 0; i < b.segments.size(); ++i)
    result.segments[i].input = segment_input(b, b.segments[i], c.frames, c.render_size);
  std::vector<std::optional<SegmentFrames>> coarse_inputs(b.segments.size());  // on first visit

  const MaskFitSettings mask_fit = mask_fit_settings(c);
  std::vector<std::array<bool, 2>> tracked(b.segments.size(), {false, false});  // by side
  std::optional<std::size_t> previous;
  for (std::size_t v = 0; v < result.visits.size(); ++v) {
    const std::size_t si = result.visits[v];
    const Segment& seg = b.segments[si];
    SolvedSegment& solved = result.segments[si];
    std::vector<SegmentStart> starts;
    if (solved.visits == 0) {
      if (seg.type == SegmentType::Static)
        starts =
            static_starts(b, solved.input, result.resting, object.centre, 1.0, c.static_yaws,
                          c.static_starts == StaticStarts::Resting ? object.silhouette_area : 0.0);
      else if (seg.type == SegmentType::Stable)
        starts = stable_starts(c.priors, b.object.category, *seg.hand, solved.input, object.centre,
                               1.0, c.spread_starts);
      else
        starts = unstable_starts(1.0);
    }
    if (previous && propagates(c.method)) {
      const SolvedSegment& from = result.segments[*previous];
      const SolvedStart& best = from.starts[from.chosen];
      starts.push_back(propagated_start(b, *previous, from.input, best.poses, best.scale, si,
                                        solved.input, c.into_unstable == IntoUnstable::AtRest));
    }
    const auto begin = std::chrono::steady_clock::now();
    if (seg.type == SegmentType::Stable && c.tracked_start && propagates(c.method))
      for (int side = 0; side < 2; ++side) {
        const auto from = static_beyond_unstable(b, si, side == 0 ? -1 : 1);
        if (!from || tracked[si][side] || result.segments[*from].visits == 0) continue;
        const SolvedSegment& s = result.segments[*from];
        const SolvedStart& best = s.starts[s.chosen];
        tracked[si][side] = true;
        if (auto start = tracked_start(energies, b, *from, best.poses[0], best.scale, si,
                                       solved.input, c.render_size, mask_fit))
          starts.push_back(*start);
      }
    energies.set_segment(solved.input.energies);
    if (coarse_energies) {
      std::optional<SegmentFrames>& frames = coarse_inputs[si];
      if (!frames) frames = segment_input(b, seg, c.frames, coarse_size).energies;
      coarse_energies->set_segment(*frames);
    }
    const SolverSettings settings =
        solver_settings(c, seg.type, result.scale_optimised, solved.input, moments);
    const auto ran = solve_segment(
        energies, starts, settings,
        [&](int step, double best) {
          if (on_step)
            on_step({v + 1, result.visits.size(), si, step, c.iterations, starts.size(), best});
        },
        coarse);
    solved.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    solved.starts.insert(solved.starts.end(), ran.begin(), ran.end());
    ++solved.visits;
    try {
      solved.chosen = choose_start(solved, c.select, solved.reason);
    } catch (const Error& e) {
      throw Error(ErrorKind::Numerical, describe(seg, si) + ": " + e.what());
    }
    previous = si;
  }
  if (c.unseen_hand == UnseenHand::Fit) {
    const auto begin = std::chrono::steady_clock::now();
    result.unseen_hand =
        track_unseen_hand_frames(energies, b, pose_samples(result), c.render_size, mask_fit);
    result.unseen_hand_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  }
  return result;
}

}  // namespace copvk::cop
