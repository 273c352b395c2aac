// The optimiser's pieces: Adam, the pose parameters and their gradients (against central
// differences), and the batched segment solver recovering a known pose from masks.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "copvk/engine/error.h"
#include "copvk/optim/geometry/mesh_normals.h"
#include "copvk/optim/geometry/row_major.h"
#include "copvk/optim/pose/pose_parameters.h"
#include "copvk/optim/solver/adam.h"
#include "copvk/optim/solver/segment_solver.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;

namespace {

Eigen::Isometry3d pose_of(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (axis_angle.norm() > 0)
    T.linear() = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace

TEST_CASE("Adam: first steps move by the learning rate, and a quadratic converges", "[solver]") {
  Adam adam(3, {0.1});
  Eigen::VectorXd x(3);
  x << 1, -2, 0.5;
  Eigen::VectorXd g(3);
  g << 4, -0.001, 0;
  adam.step(x, g);
  // m_hat / sqrt(v_hat) = g / |g| on the first step: each moves by lr against its gradient's
  // sign; a zero gradient does not move.
  CHECK(x[0] == Approx(0.9).epsilon(1e-6));
  CHECK(x[1] == Approx(-1.9).epsilon(1e-4));
  CHECK(x[2] == 0.5);

  const Eigen::Vector3d target(0.3, -0.7, 2.0), curvature(1, 10, 100);
  Adam fit(3, {0.05});
  Eigen::VectorXd y = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::VectorXd grad = 2 * curvature.cwiseProduct(y - target);
    fit.step(y, grad);
  }
  CHECK((y - target).norm() < 1e-3);
}

TEST_CASE("Adam: non-finite gradient entries count as zero", "[solver]") {
  Adam adam(3);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(3), g(3);
  g << std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1;
  CHECK(adam.step(x, g) == 2);
  CHECK(x[0] == 1);
  CHECK(x[1] == 1);
  CHECK(x[2] < 1);
  CHECK_THROWS_AS(adam.step(x, Eigen::VectorXd::Ones(2)), Error);
}

TEST_CASE("pose parameters: gradients match central differences, every layout", "[solver]") {
  // E = sum_t <W_t, R_t> + w_t . t_t + c_t s over the masks' poses, plus the same with other
  // coefficients over the geometric terms' poses: linear in each pose, so its gradients are
  // exactly what SegmentEvaluation::grad and geometry_grad hold.
  const std::uint32_t T = 3;
  std::vector<PoseGradient> per_frame(T), geometry(T);
  for (std::uint32_t t = 0; t < T; ++t) {
    per_frame[t].rotation = Eigen::Matrix3d::Random();
    per_frame[t].translation = Eigen::Vector3d::Random();
    per_frame[t].scale = 0.3 * (t + 1);
    geometry[t].rotation = Eigen::Matrix3d::Random();
    geometry[t].translation = Eigen::Vector3d::Random();
    geometry[t].scale = -0.2 * (t + 1);
  }
  const auto linear = [](const PoseGradient& g, const Eigen::Isometry3d& pose, double scale) {
    return g.rotation.cwiseProduct(pose.linear()).sum() + g.translation.dot(pose.translation()) +
           g.scale * scale;
  };
  const HandCorrectionPrior prior{0.7, 0.02, 0.1};
  const auto energy = [&](const PoseParameters& p) {
    double e = 0;
    for (std::uint32_t t = 0; t < T; ++t)
      e += linear(per_frame[t], p.pose(t), p.scale()) +
           linear(geometry[t], p.geometry_pose(t), p.scale());
    Eigen::VectorXd unused = Eigen::VectorXd::Zero(p.values().size());
    return e + p.correction_prior(prior, unused);
  };
  for (PoseLayout layout : {PoseLayout::Shared, PoseLayout::PerFrame, PoseLayout::CorrectedHand}) {
    PoseParameters p(layout, T, pose_of({0.3, -0.5, 0.8}, {0.1, 0.2, 0.5}), 1.1, true);
    CHECK(p.values().size() == (layout == PoseLayout::Shared     ? 10
                                : layout == PoseLayout::PerFrame ? 28
                                                                 : 37));
    // Off the orthonormal manifold, where Gram-Schmidt does real work, and corrections away
    // from the identity.
    p.values().head<6>() += Eigen::Matrix<double, 6, 1>::Random() * 0.2;
    if (layout == PoseLayout::CorrectedHand)
      p.values().segment(9, 9 * T) += Eigen::VectorXd::Random(9 * T) * 0.1;
    Eigen::VectorXd analytic = p.gradient(per_frame, geometry);
    const double prior_energy = p.correction_prior(prior, analytic);
    CHECK((layout == PoseLayout::CorrectedHand ? prior_energy > 0 : prior_energy == 0));
    for (Eigen::Index i = 0; i < p.values().size(); ++i) {
      const double h = 1e-6, x = p.values()[i];
      p.values()[i] = x + h;
      const double up = energy(p);
      p.values()[i] = x - h;
      const double down = energy(p);
      p.values()[i] = x;
      INFO("layout " << int(layout) << " value " << i);
      CHECK(analytic[i] == Approx((up - down) / (2 * h)).margin(1e-6));
    }
  }
  PoseParameters held(PoseLayout::Shared, T, Eigen::Isometry3d::Identity(), 0.8, false);
  CHECK(held.values().size() == 9);
  CHECK(held.scale() == 0.8);
  CHECK(held.valid());
  held.values()[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(held.valid());

  // A start per frame: each frame begins at its own pose; with corrected hands the middle
  // frame's is shared and the others are reached by their corrections.
  const std::vector<Eigen::Isometry3d> starts = {pose_of({0.1, 0, 0}, {0, 0, 0.4}),
                                                 pose_of({0, 0.7, 0}, {0.1, 0, 0.5}),
                                                 pose_of({0, 0, -2.0}, {0, 0.2, 0.6})};
  for (PoseLayout layout : {PoseLayout::PerFrame, PoseLayout::CorrectedHand}) {
    const PoseParameters own(layout, T, starts, 1.2, false);
    CHECK(own.layout() == layout);
    for (std::uint32_t t = 0; t < T; ++t) CHECK(own.pose(t).isApprox(starts[t], 1e-12));
    CHECK(own.geometry_pose(0).isApprox(layout == PoseLayout::PerFrame ? starts[0] : starts[1],
                                        1e-12));
    CHECK_THROWS_AS(PoseParameters(layout, T, std::span(starts).first(2), 1.2, false), Error);
  }
  CHECK_THROWS_AS(PoseParameters(PoseLayout::Shared, T, starts, 1.2, false), Error);
  // A single start: the hand uncorrected at first, the prior 0 there.
  const PoseParameters fresh(PoseLayout::CorrectedHand, T, starts[0], 1.0, false);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(fresh.values().size());
  CHECK(fresh.correction_prior(prior, g) == 0);
  CHECK(g.isZero());
  for (std::uint32_t t = 0; t < T; ++t) {
    CHECK(fresh.pose(t).isApprox(starts[0], 1e-12));
    CHECK(fresh.correction(t).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  }
}

TEST_CASE("segment solver: a static object is found from its masks, starts batched", "[solver]") {
  constexpr int kSize = 64;
  test::Mesh mesh = test::two_boxes();
  for (float& v : mesh.vertices) v *= 0.1f;  // 13 cm long
  ObjectMesh object{mesh.vertices, mesh.faces, angle_weighted_normals(mesh.vertices, mesh.faces)};
  const Intrinsics K{90, 90, kSize / 2.0f, kSize / 2.0f};
  const Eigen::Isometry3d truth = pose_of({0.2, 0.4, -0.3}, {0.01, -0.02, 0.0});
  SegmentFrames frames;
  frames.frames = 4;
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, {kSize, kSize});
  for (int t = 0; t < 4; ++t) {
    // Cameras 0.45 m away, around the object: a silhouette from each side.
    const Eigen::Isometry3d camera_from_world =
        pose_of({0, 0, 0}, {0, 0, 0.45}) * pose_of({0.5 * t, 0.8 * t, 0}, {0, 0, 0});
    frames.T_camera_from_frame.push_back(row_major(camera_from_world));
    frames.crop_intrinsics.push_back(K);
    const View view{row_major(camera_from_world * truth), 1.0f, K};
    for (float s : renderer.render(std::span(&view, 1)))
      frames.labels.push_back(std::uint8_t(s > 0.5f ? Label::Object : Label::Background));
  }
  SegmentEnergies energies(test::context(), object, {kSize, kSize});
  energies.set_segment(frames);

  const SegmentStart near{truth * pose_of({0.12, -0.1, 0.05}, {0.012, -0.008, 0.01}), 1.0, "near"};
  const SegmentStart far{truth * pose_of({2.5, 0.3, 0}, {0.03, 0.02, 0}), 1.0, "far"};
  SolverSettings settings;
  settings.layout = PoseLayout::Shared;
  settings.optimise_scale = false;
  settings.iterations = 150;
  int steps = 0;
  const auto together = solve_segment(energies, std::vector{near, far}, settings,
                                      [&](int step, double) { steps = step; });
  CHECK(steps == 150);
  REQUIRE(together.size() == 2);
  const auto mean_error = [&](const Eigen::Isometry3d& pose) {
    double sum = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Eigen::Vector3d p(mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                              mesh.vertices[3 * v + 2]);
      sum += (truth * p - pose * p).norm();
    }
    return sum / double(mesh.vertex_count());
  };
  const double before = mean_error(near.T_frame_from_object);
  const double after = mean_error(together[0].poses[0]);
  INFO("mean vertex error " << before << " m -> " << after << " m; IoU " << together[0].iou
                            << ", the far start's " << together[1].iou);
  CHECK(before > 0.015);
  CHECK(after < 0.004);
  CHECK(together[0].iou > 0.9);
  CHECK(together[0].iou > together[1].iou);
  CHECK(together[0].source == "near");
  CHECK_FALSE(together[0].diverged);
  CHECK(together[0].zeroed_gradients == 0);

  CHECK(together[0].steps == 150);
  // The energy at every step: as many as the steps, falling from the start to near the end's.
  REQUIRE(together[0].energy_trace.size() == 150);
  CHECK(together[0].energy_trace.front() > 2 * together[0].energy_trace.back());
  CHECK(together[0].energy_trace.back() == Approx(together[0].total).epsilon(0.2));

  // Dropping losers: after 20 steps only the start with the higher IoU goes on.
  SolverSettings pruned = settings;
  pruned.prune_after = 20;
  pruned.keep = 1;
  const auto kept = solve_segment(energies, std::vector{far, near}, pruned);
  CHECK(kept[0].steps == 20);
  CHECK(kept[0].energy_trace.size() == 20);
  CHECK(kept[0].dropped);
  CHECK(kept[1].steps == 150);
  CHECK_FALSE(kept[1].dropped);
  CHECK_FALSE(together[1].dropped);
  CHECK(kept[1].poses[0].isApprox(together[0].poses[0], 1e-5));

  // Many starts are thinned in stages: 9 -> 3 at step 20, -> 1 at step 40; the near one stays.
  std::vector<SegmentStart> many(8, far);
  many.push_back(near);
  const auto staged = solve_segment(energies, many, pruned);
  std::size_t at_20 = 0, at_40 = 0;
  for (std::size_t k = 0; k < 8; ++k) {
    CHECK(staged[k].dropped);
    at_20 += staged[k].steps == 20;
    at_40 += staged[k].steps == 40;
  }
  CHECK(at_20 == 6);
  CHECK(at_40 == 2);
  CHECK(staged[8].steps == 150);
  CHECK_FALSE(staged[8].dropped);

  // Batched starts do not interact: alone, the near start ends in the same place.
  const auto alone = solve_segment(energies, std::vector{near}, settings);
  CHECK(alone[0].poses[0].isApprox(together[0].poses[0], 1e-5));
  CHECK(alone[0].total == Approx(together[0].total).epsilon(1e-5));

  // A start with a pose per frame begins each frame there; a shared layout refuses it.
  SegmentStart own = near;
  own.per_frame = {far.T_frame_from_object, near.T_frame_from_object, far.T_frame_from_object,
                   near.T_frame_from_object};
  CHECK_THROWS_AS(solve_segment(energies, std::vector{own}, settings), Error);
  SolverSettings per_frame = settings;
  per_frame.layout = PoseLayout::PerFrame;
  per_frame.iterations = 0;
  const auto started = solve_segment(energies, std::vector{own}, per_frame);
  REQUIRE(started[0].poses.size() == 4);
  for (std::size_t t = 0; t < 4; ++t) CHECK(started[0].poses[t].isApprox(own.per_frame[t], 1e-6));
}

TEST_CASE("segment solver: an object rigid in a jittered hand, the hand corrected", "[solver]") {
  // The hand estimate is off by up to a centimetre and a few degrees per frame; the object is
  // rigid in the true hand. Held by E_SG alone, the object follows the estimate's jitter; with
  // the hand corrected per frame (PoseLayout::CorrectedHand) it follows the masks and the
  // contacts together.
  constexpr int kSize = 64;
  constexpr std::uint32_t T = 6;
  test::Mesh mesh = test::two_boxes();
  for (float& v : mesh.vertices) v *= 0.1f;
  const std::vector<float> normals = angle_weighted_normals(mesh.vertices, mesh.faces);
  ObjectMesh object{mesh.vertices, mesh.faces, normals};
  const Intrinsics K{90, 90, kSize / 2.0f, kSize / 2.0f};
  const Eigen::Isometry3d in_hand = pose_of({0.3, -0.2, 0.1}, {0.02, 0.01, 0.06});
  SilhouetteRenderer renderer(test::context(), mesh.vertices, mesh.faces, {kSize, kSize});
  SegmentFrames frames;
  frames.frames = T;
  HandContacts hand;
  hand.frames = T;
  hand.fingertip_regions = 5;
  // Contacts on the object's surface in the hand frame, normals facing into it: 8 regions of
  // 3 vertices, the same every frame (the grasp holds).
  std::vector<float> positions, inward;
  for (std::uint32_t r = 0; r < 8; ++r)
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::size_t v = (7 * (3 * r + j) + 3) % mesh.vertex_count();
      const Eigen::Vector3d p =
          in_hand *
          Eigen::Vector3d(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
      const Eigen::Vector3d n =
          in_hand.linear() *
          Eigen::Vector3d(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
      for (int k = 0; k < 3; ++k) {
        positions.push_back(float(p[k]));
        inward.push_back(float(-n[k]));
      }
    }
  for (std::uint32_t r = 0; r <= 8; ++r) hand.region_offsets.push_back(3 * r);
  std::vector<Eigen::Isometry3d> truth, estimate;
  for (std::uint32_t t = 0; t < T; ++t) {
    const Eigen::Isometry3d camera_from_hand =
        pose_of({0, 0, 0}, {0, 0, 0.45}) * pose_of({0.4 * t, 0.6 * t, 0.2}, {0, 0, 0});
    const double s = t % 2 ? 1 : -1;
    const Eigen::Isometry3d error =
        pose_of({0.03 * s, -0.04 * s, 0.02}, {0.008 * s, -0.006, 0.007 * s});
    truth.push_back(camera_from_hand * in_hand);
    estimate.push_back(camera_from_hand * error);
    frames.T_camera_from_frame.push_back(row_major(estimate.back()));
    frames.crop_intrinsics.push_back(K);
    const View view{row_major(truth.back()), 1.0f, K};
    for (float x : renderer.render(std::span(&view, 1)))
      frames.labels.push_back(std::uint8_t(x > 0.5f ? Label::Object : Label::Background));
    hand.positions.insert(hand.positions.end(), positions.begin(), positions.end());
    hand.normals.insert(hand.normals.end(), inward.begin(), inward.end());
  }
  frames.hand = hand;
  SegmentEnergies energies(test::context(), object, {kSize, kSize});
  energies.set_segment(frames);

  const SegmentStart start{in_hand * pose_of({0.05, 0.02, -0.04}, {0.01, -0.008, 0.005}), 1.0,
                           "near"};
  const auto error_cm = [&](const SolvedStart& s) {
    double sum = 0;
    for (std::uint32_t t = 0; t < T; ++t)
      for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Eigen::Vector3d p(mesh.vertices[3 * v], mesh.vertices[3 * v + 1],
                                mesh.vertices[3 * v + 2]);
        sum += (estimate[t] * s.poses[t] * p - truth[t] * p).norm();
      }
    return 100 * sum / double(T * mesh.vertex_count());
  };
  SolverSettings settings;
  settings.optimise_scale = false;
  settings.iterations = 150;
  settings.layout = PoseLayout::PerFrame;
  settings.weights.geometry.pull = false;  // at the truth every contact touches; E_SG holds it
  const auto held = solve_segment(energies, std::vector{start}, settings);
  settings.layout = PoseLayout::CorrectedHand;
  settings.correction = {0.01, 0.01, 0.0873};
  const auto corrected = solve_segment(energies, std::vector{start}, settings);
  REQUIRE(corrected[0].hand_corrections.size() == T);
  INFO("held by E_SG: " << error_cm(held[0]) << " cm, IoU " << held[0].iou
                        << "; corrected hand: " << error_cm(corrected[0]) << " cm, IoU "
                        << corrected[0].iou << ", prior " << corrected[0].hand_prior);
  CHECK(error_cm(corrected[0]) < 0.75 * error_cm(held[0]));  // 0.47 against 0.74 cm
  CHECK(corrected[0].iou > held[0].iou);
  CHECK(corrected[0].hand_prior > 0);
  CHECK(corrected[0].total ==
        Approx(corrected[0].mask + corrected[0].stable_grasp + corrected[0].push +
               corrected[0].pull + corrected[0].hand_prior));
  // The corrections undo the estimate's error: the corrected hand carries the object where the
  // true one does.
  for (std::uint32_t t = 0; t < T; ++t) {
    const Eigen::Isometry3d object = estimate[t] * corrected[0].poses[t];
    CHECK((object.translation() - truth[t].translation()).norm() < 0.006);
  }
}
