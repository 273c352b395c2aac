#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "copvk/engine/error.h"
#include "copvk/engine/geometry_energies.h"
#include "reference/geometry_reference.h"
#include "support/scenes.h"
#include "support/test_context.h"

using namespace copvk;
using Catch::Matchers::Contains;

namespace {

using Pose = std::array<float, 16>;

Pose random_pose(std::mt19937& rng, float angle, float offset) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  float ax = n(rng), ay = n(rng), az = n(rng);
  const float len = std::sqrt(ax * ax + ay * ay + az * az);
  ax /= len, ay /= len, az /= len;
  const float a = angle * std::uniform_real_distribution<float>(-1, 1)(rng);
  const float c = std::cos(a), s = std::sin(a), t = 1 - c;
  return {t * ax * ax + c,
          t * ax * ay - s * az,
          t * ax * az + s * ay,
          offset * n(rng),
          t * ax * ay + s * az,
          t * ay * ay + c,
          t * ay * az - s * ax,
          offset * n(rng),
          t * ax * az - s * ay,
          t * ay * az + s * ax,
          t * az * az + c,
          offset * n(rng),
          0,
          0,
          0,
          1};
}

Pose identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

struct Segment {
  test::Mesh object;
  std::vector<float> normals;
  HandContacts hand;
  std::vector<Pose> poses;
  std::vector<float> scales;
};

// A 3 cm ball, K inits x T frames of poses near identity, and C contact vertices in 8 regions
// scattered about 1-4 cm from its centre with random normals.
Segment random_segment(std::uint32_t K, std::uint32_t T, std::uint32_t per_region,
                       std::uint32_t seed) {
  std::mt19937 rng(seed);
  Segment s;
  s.object = test::icosphere(1, 0.03f);
  for (std::size_t i = 0; i < s.object.vertices.size(); i += 3) {
    const float* p = &s.object.vertices[i];
    const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int c = 0; c < 3; ++c) s.normals.push_back(p[c] / len);
  }
  s.hand.frames = T;
  for (std::uint32_t r = 0; r <= 8; ++r) s.hand.region_offsets.push_back(r * per_region);
  const std::uint32_t C = 8 * per_region;
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> radius(0.01f, 0.04f), weight(100.0f, 600.0f);
  std::vector<float> base;
  for (std::uint32_t c = 0; c < C; ++c) {
    float d[3] = {n(rng), n(rng), n(rng)};
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const float r = radius(rng);
    for (float x : d) base.push_back(x / len * r);
  }
  for (std::uint32_t t = 0; t < T; ++t) {
    for (std::uint32_t c = 0; c < C; ++c) {
      float m[3] = {n(rng), n(rng), n(rng)};
      const float len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      for (int i = 0; i < 3; ++i) {
        s.hand.positions.push_back(base[3 * c + i] + 0.002f * n(rng));
        s.hand.normals.push_back(m[i] / len);
      }
    }
    s.hand.frame_weights.push_back(weight(rng));
  }
  for (std::uint32_t i = 0; i < K * T; ++i) s.poses.push_back(random_pose(rng, 0.3f, 0.01f));
  for (std::uint32_t k = 0; k < K; ++k)
    s.scales.push_back(std::uniform_real_distribution<float>(0.8f, 1.2f)(rng));
  return s;
}

reference::GeometryScene reference_of(const Segment& s) {
  reference::GeometryScene r;
  r.inits = s.scales.size();
  r.frames = s.hand.frames;
  r.vertices = s.object.vertex_count();
  for (std::size_t kt = 0; kt < s.poses.size(); ++kt) {
    const Pose& p = s.poses[kt];
    const double scale = s.scales[kt / r.frames];
    for (std::size_t v = 0; v < r.vertices; ++v)
      for (int row = 0; row < 3; ++row) {
        double pos = p[4 * row + 3], nrm = 0;
        for (int c = 0; c < 3; ++c) {
          pos += double(p[4 * row + c]) * scale * s.object.vertices[3 * v + c];
          nrm += double(p[4 * row + c]) * s.normals[3 * v + c];
        }
        r.posed.push_back(pos);
        r.posed_normals.push_back(nrm);
      }
  }
  r.contacts.assign(s.hand.positions.begin(), s.hand.positions.end());
  r.contact_normals.assign(s.hand.normals.begin(), s.hand.normals.end());
  r.region_offsets = s.hand.region_offsets;
  r.fingertip_regions = s.hand.fingertip_regions;
  r.frame_weights.assign(s.hand.frame_weights.begin(), s.hand.frame_weights.end());
  return r;
}

double relative(double gpu, double ref) {
  return std::abs(gpu - ref) / std::max(std::abs(ref), 1e-12);
}

// Largest element error over the largest reference element.
double relative_error(const std::vector<float>& gpu, const std::vector<double>& ref) {
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    worst = std::max(worst, std::abs(double(gpu[i]) - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return scale > 0 ? worst / scale : worst;
}

std::vector<float> dense_normal_gradients(const GeometryResult& g, std::size_t size,
                                          std::size_t V) {
  std::vector<float> out(size, 0.0f);
  for (const auto& e : g.grad_normals)
    for (int c = 0; c < 3; ++c) out[(e.pose * V + e.vertex) * 3 + c] += e.grad[c];
  return out;
}

struct Evaluated {
  GeometryResult sg, push, pull;
};

Evaluated evaluate_each(const Segment& s) {
  GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
  energies.set_hand(s.hand);
  return {energies.evaluate(s.poses, s.scales, {true, false, false}),
          energies.evaluate(s.poses, s.scales, {false, true, false}),
          energies.evaluate(s.poses, s.scales, {false, false, true})};
}

void check_against_reference(const Segment& s) {
  const auto ref = reference::geometry_energies(reference_of(s));
  const Evaluated gpu = evaluate_each(s);
  for (std::size_t k = 0; k < s.scales.size(); ++k) {
    INFO("init " << k);
    REQUIRE(ref.stable_grasp[k] > 0);
    CHECK(relative(gpu.sg.stable_grasp[k], ref.stable_grasp[k]) <= 1e-4);
    CHECK(relative(gpu.push.push[k], ref.push[k]) <= 1e-4);
    CHECK(relative(gpu.pull.pull[k], ref.pull[k]) <= 1e-4);
  }
  CHECK(relative_error(gpu.sg.grad_vertices, ref.grad_stable_grasp) <= 1e-4);
  CHECK(relative_error(gpu.push.grad_vertices, ref.grad_push) <= 1e-4);
  CHECK(relative_error(gpu.pull.grad_vertices, ref.grad_pull) <= 1e-4);
  CHECK(relative_error(
            dense_normal_gradients(gpu.pull, ref.grad_pull_normals.size(), s.object.vertex_count()),
            ref.grad_pull_normals) <= 1e-4);
}

}  // namespace

TEST_CASE("hand-object energies match the double-precision reference", "[geometry]") {
  // T = 7, 16 and 20 take the 8-, 16- and 32-input sorting networks.
  for (auto [K, T, seed] :
       {std::tuple{3u, 7u, 1u}, std::tuple{2u, 16u, 2u}, std::tuple{2u, 20u, 3u}}) {
    INFO("K " << K << " T " << T);
    Segment s = random_segment(K, T, 4, seed);
    const auto ref = reference::geometry_energies(reference_of(s));
    REQUIRE(ref.push[0] > 0);  // some object vertices lie behind the contact normals
    check_against_reference(s);
  }
}

TEST_CASE("E_SG with tied distances matches the all-pairs reference", "[geometry]") {
  // Frames 0-2 and 4-5 repeat the hand and the pose exactly: their distances tie, where the
  // sign of each difference is 0.
  Segment s = random_segment(2, 7, 3, 7);
  const std::size_t C = s.hand.contacts();
  for (std::uint32_t t : {1u, 2u, 5u}) {
    const std::uint32_t from = t == 5u ? 4u : 0u;
    std::copy_n(s.hand.positions.begin() + from * C * 3, C * 3,
                s.hand.positions.begin() + t * C * 3);
    for (std::size_t k = 0; k < 2; ++k) s.poses[k * 7 + t] = s.poses[k * 7 + from];
  }
  std::mt19937 rng(3);
  for (float& w : s.hand.frame_weights) w = std::uniform_real_distribution<float>(1, 50)(rng);
  check_against_reference(s);
}

TEST_CASE("reference gradients match central finite differences", "[geometry]") {
  Segment s = random_segment(1, 4, 3, 11);
  auto scene = reference_of(s);
  const auto ref = reference::geometry_energies(scene);
  auto total = [](const reference::GeometryValue& g, int term) {
    return term == 0 ? g.stable_grasp[0] : term == 1 ? g.push[0] : g.pull[0];
  };
  std::mt19937 rng(4);
  std::uniform_int_distribution<std::size_t> pick(0, scene.posed.size() - 1);
  const double h = 1e-7;
  for (int term = 0; term < 3; ++term) {
    const auto& grad = term == 0   ? ref.grad_stable_grasp
                       : term == 1 ? ref.grad_push
                                   : ref.grad_pull;
    int checked = 0;
    for (int trial = 0; trial < 400 && checked < 12; ++trial) {
      const std::size_t i = pick(rng);
      if (grad[i] == 0 && trial % 4 != 0) continue;  // mostly coordinates that matter
      auto plus = scene, minus = scene;
      plus.posed[i] += h;
      minus.posed[i] -= h;
      const double fd = (total(reference::geometry_energies(plus), term) -
                         total(reference::geometry_energies(minus), term)) /
                        (2 * h);
      INFO("term " << term << " coordinate " << i);
      CHECK(std::abs(fd - grad[i]) <= 1e-5 * std::max(1.0, std::abs(grad[i])));
      ++checked;
    }
    CHECK(checked == 12);
  }
  // E_pull through the nearest vertex's normal.
  int checked = 0;
  for (std::size_t i = 0; i < scene.posed_normals.size() && checked < 6; ++i) {
    if (ref.grad_pull_normals[i] == 0) continue;
    auto plus = scene, minus = scene;
    plus.posed_normals[i] += h;
    minus.posed_normals[i] -= h;
    const double fd =
        (reference::geometry_energies(plus).pull[0] - reference::geometry_energies(minus).pull[0]) /
        (2 * h);
    CHECK(std::abs(fd - ref.grad_pull_normals[i]) <= 1e-5 * std::max(1.0, std::abs(fd)));
    ++checked;
  }
  CHECK(checked == 6);
}

// E_pull's search visits clusters of object vertices nearest first and skips the rest by
// their bounding spheres (culling_bounds.h): it must still find the brute-force vertex. A
// 642-vertex ball makes 21 clusters; contact vertices lie 1 mm to 3 cm off its surface; its last 41
// vertices repeat earlier ones with other normals, so an exact tie that went to the higher index
// would move the normal gradient.
Segment clustered_segment(std::uint32_t seed) {
  Segment s = random_segment(2, 5, 6, seed);
  s.object = test::icosphere(3, 0.03f);
  s.normals.clear();
  const std::size_t unique = s.object.vertex_count();
  for (std::size_t v = 0; v < unique; ++v)
    for (int c = 0; c < 3; ++c) s.normals.push_back(s.object.vertices[3 * v + c] / 0.03f);
  for (std::size_t v = 0; v < unique; v += 16)
    for (int c = 0; c < 3; ++c) {
      s.object.vertices.push_back(s.object.vertices[3 * v + c]);
      s.normals.push_back(c == 0 ? 1.0f : 0.0f);
    }
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> near(0.001f, 0.005f), far(0.005f, 0.03f);
  for (std::size_t i = 0; i < s.hand.positions.size(); i += 3) {
    float d[3] = {n(rng), n(rng), n(rng)};
    const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const float r = 0.03f + (i % 2 ? near(rng) : far(rng));
    for (int c = 0; c < 3; ++c) s.hand.positions[i + c] = d[c] / len * r;
  }
  return s;
}

TEST_CASE("E_pull with a reach stops pulling the fingertips beyond it", "[geometry]") {
  // Contact vertices 3 mm to 3 cm off a ball: with a 1 cm reach some regions are pulled and
  // some only add the reach.
  const Segment s = clustered_segment(21);
  reference::GeometryScene scene = reference_of(s);
  const auto full = reference::geometry_energies(scene);
  scene.pull_reach = 0.01;
  const auto ref = reference::geometry_energies(scene);
  GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
  energies.set_hand(s.hand);
  GeometryTerms terms{false, false, true};
  terms.pull_reach = 0.01f;
  const GeometryResult gpu = energies.evaluate(s.poses, s.scales, terms);
  for (std::size_t k = 0; k < s.scales.size(); ++k) {
    INFO("init " << k);
    REQUIRE(ref.pull[k] < full.pull[k]);  // some region lies beyond the reach
    CHECK(relative(gpu.pull[k], ref.pull[k]) <= 1e-4);
  }
  const auto nonzero = [](const std::vector<double>& g) {
    return std::count_if(g.begin(), g.end(), [](double x) { return x != 0; });
  };
  REQUIRE(nonzero(ref.grad_pull) > 0);                        // some are pulled
  REQUIRE(nonzero(ref.grad_pull) < nonzero(full.grad_pull));  // not all of them
  CHECK(relative_error(gpu.grad_vertices, ref.grad_pull) <= 1e-4);
  CHECK(relative_error(
            dense_normal_gradients(gpu, ref.grad_pull_normals.size(), s.object.vertex_count()),
            ref.grad_pull_normals) <= 1e-4);
}

TEST_CASE("E_pull's clustered search finds the brute-force nearest vertex", "[geometry]") {
  SECTION("contact vertices a few millimetres off a posed ball") {
    const Segment s = clustered_segment(21);
    const auto ref = reference::geometry_energies(reference_of(s));
    GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
    energies.set_hand(s.hand);
    const GeometryResult gpu = energies.evaluate(s.poses, s.scales, {false, false, true});
    for (std::size_t k = 0; k < s.scales.size(); ++k)
      CHECK(relative(gpu.pull[k], ref.pull[k]) <= 1e-4);
    CHECK(relative_error(gpu.grad_vertices, ref.grad_pull) <= 1e-4);
    CHECK(relative_error(
              dense_normal_gradients(gpu, ref.grad_pull_normals.size(), s.object.vertex_count()),
              ref.grad_pull_normals) <= 1e-4);
  }
  SECTION("contact vertices exactly on repeated vertices take the lower index") {
    Segment s = clustered_segment(22);
    for (auto& p : s.poses) p = identity();
    s.scales.assign(s.scales.size(), 1.0f);
    const std::size_t C = s.hand.contacts(), unique = 642;
    for (std::uint32_t t = 0; t < s.hand.frames; ++t)
      for (std::uint32_t r = 0; r < 5; ++r)
        std::copy_n(&s.object.vertices[3 * (16 * (7 * r + t))], 3,
                    &s.hand.positions[3 * (t * C + s.hand.region_offsets[r])]);
    const auto ref = reference::geometry_energies(reference_of(s));
    GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
    energies.set_hand(s.hand);
    const GeometryResult gpu = energies.evaluate(s.poses, s.scales, {false, false, true});
    REQUIRE(gpu.grad_normals.size() == s.poses.size() * 5);
    for (const auto& g : gpu.grad_normals) CHECK(g.vertex < unique);
    CHECK(relative_error(
              dense_normal_gradients(gpu, ref.grad_pull_normals.size(), s.object.vertex_count()),
              ref.grad_pull_normals) <= 1e-4);
    CHECK(relative_error(gpu.grad_vertices, ref.grad_pull) <= 1e-4);
  }
}

TEST_CASE("degenerate segments: one frame, no contacts, coincident vertices", "[geometry]") {
  SECTION("T = 1 has E_SG = 0 and no E_SG gradient") {
    Segment s = random_segment(2, 1, 3, 5);
    const Evaluated gpu = evaluate_each(s);
    for (double e : gpu.sg.stable_grasp) CHECK(e == 0.0);
    for (float g : gpu.sg.grad_vertices) REQUIRE(g == 0.0f);
    CHECK(gpu.pull.pull[0] > 0);  // the other terms still work on one frame
  }
  SECTION("empty contact regions give zero energies and gradients") {
    Segment s = random_segment(2, 5, 0, 6);
    REQUIRE(s.hand.contacts() == 0);
    GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
    energies.set_hand(s.hand);
    const GeometryResult g = energies.evaluate(s.poses, s.scales);
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(g.stable_grasp[k] == 0.0);
      CHECK(g.push[k] == 0.0);
      CHECK(g.pull[k] == 0.0);
    }
    for (float x : g.grad_vertices) REQUIRE(x == 0.0f);
    CHECK(g.grad_normals.empty());
  }
  SECTION("contact vertices on object vertices") {
    Segment s = random_segment(1, 4, 3, 8);
    for (auto& p : s.poses) p = identity();
    s.scales = {1.0f};
    // One contact vertex per region sits exactly on the same object vertex in every frame (only
    // one each, always the same: the ball's symmetry would otherwise make distances tie up to
    // rounding, where float and double may order them differently).
    const std::size_t C = s.hand.contacts();
    for (std::uint32_t t = 0; t < 4; ++t)
      for (std::uint32_t r = 0; r < 8; ++r)
        std::copy_n(&s.object.vertices[3 * (5 * r)], 3,
                    &s.hand.positions[3 * (t * C + s.hand.region_offsets[r])]);
    const auto ref = reference::geometry_energies(reference_of(s));
    const Evaluated gpu = evaluate_each(s);
    CHECK(relative(gpu.sg.stable_grasp[0], ref.stable_grasp[0]) <= 1e-4);
    CHECK(relative(gpu.push.push[0], ref.push[0]) <= 1e-4);
    CHECK(std::abs(gpu.pull.pull[0] - ref.pull[0]) <= 1e-4 * std::max(1.0, ref.pull[0]));
    CHECK(relative_error(gpu.sg.grad_vertices, ref.grad_stable_grasp) <= 1e-4);
    CHECK(relative_error(gpu.push.grad_vertices, ref.grad_push) <= 1e-4);
    CHECK(relative_error(gpu.pull.grad_vertices, ref.grad_pull) <= 1e-4);
  }
}

TEST_CASE("bad geometry input is rejected with clear errors", "[geometry][errors]") {
  Segment s = random_segment(1, 3, 2, 9);
  GeometryEnergies energies(test::context(), s.object.vertices, s.normals);
  CHECK_THROWS_WITH(energies.evaluate(s.poses, s.scales), Contains("set_hand() before"));
  HandContacts bad = s.hand;
  bad.positions[7] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(energies.set_hand(bad),
                    Contains("contact vertex") && Contains("2") && Contains("non-finite"));
  bad = s.hand;
  bad.frame_weights.pop_back();
  CHECK_THROWS_WITH(energies.set_hand(bad), Contains("expected one per frame, 3"));
  bad = s.hand;
  bad.frames = 200;
  CHECK_THROWS_WITH(energies.set_hand(bad), Contains("at most 128"));
  bad = s.hand;
  bad.fingertip_regions = 9;
  CHECK_THROWS_WITH(energies.set_hand(bad), Contains("9 fingertip regions"));
  // E_push reads a frame's contact vertices as one uniform buffer.
  const std::uint32_t too_many = test::context().limits().max_uniform_buffer_range / 16 + 1;
  HandContacts huge;
  huge.frames = 1;
  huge.region_offsets = {0, too_many};
  huge.fingertip_regions = 1;
  huge.positions.assign(std::size_t(too_many) * 3, 0.01f);
  huge.normals.assign(std::size_t(too_many) * 3, 0.0f);
  huge.frame_weights = {1.0f};
  CHECK_THROWS_WITH(energies.set_hand(huge),
                    Contains(std::to_string(too_many) + " contact vertices") &&
                        Contains("uniform buffers hold at most"));
  energies.set_hand(s.hand);
  auto poses = s.poses;
  poses[2][5] = std::numeric_limits<float>::infinity();
  CHECK_THROWS_WITH(energies.evaluate(poses, s.scales),
                    Contains("pose 2 (init 0, frame 2) is not finite"));
  CHECK_THROWS_WITH(energies.evaluate(s.poses, std::vector<float>{-1.0f}),
                    Contains("scale of init 0"));
  CHECK_THROWS_WITH(energies.evaluate(std::span(s.poses).first(2), s.scales),
                    Contains("expected K x T = 3"));
  GeometryTerms negative;
  negative.physical_weight = -0.5f;
  CHECK_THROWS_WITH(energies.evaluate(s.poses, s.scales, negative),
                    Contains("term weights must be finite numbers >= 0"));
  std::vector<float> nan_vertices = s.object.vertices;
  nan_vertices[4] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_WITH(GeometryEnergies(test::context(), nan_vertices, s.normals),
                    Contains("object vertex 1 has a non-finite value"));
  try {
    energies.set_hand(bad);
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::InvalidInput);
  }
}
