// copvk's own hand: the mesh is a closed oriented genus-0 surface that stays free of
// self-intersections over the named and random poses; proportions, skinning, mirroring, contact
// regions, limits and normals checked on their own.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>

#include "copvk/engine/error.h"
#include "copvk/optim/hands/copvk_hand.h"

using namespace copvk;

namespace {

// Bad arguments are copvk::Error of kind InvalidInput, as every library reports them.
auto invalid_input() {
  return Catch::Predicate<copvk::Error>(
      [](const copvk::Error& e) { return e.kind() == copvk::ErrorKind::InvalidInput; },
      "an InvalidInput error");
}

using Vec3 = Eigen::Vector3d;
using Triangle = std::array<Vec3, 3>;

constexpr std::array<int, 4> kFingerTipRegions = {1, 2, 3, 4};  // index, middle, ring, pinky

const CopvkHandModel& right_hand() {
  static const CopvkHandModel model = make_copvk_hand(HandSide::Right);
  return model;
}

const CopvkHandModel& left_hand() {
  static const CopvkHandModel model = make_copvk_hand(HandSide::Left);
  return model;
}

Vec3 point(std::span<const double> xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

Vec3 normal(const HandMesh& mesh, std::size_t i) {
  return {mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]};
}

Triangle triangle(std::span<const double> xyz, std::span<const std::uint32_t> faces,
                  std::size_t f) {
  return {point(xyz, faces[3 * f]), point(xyz, faces[3 * f + 1]), point(xyz, faces[3 * f + 2])};
}

double signed_volume(std::span<const double> xyz, std::span<const std::uint32_t> faces) {
  double six_v = 0;
  for (std::size_t f = 0; f < faces.size() / 3; ++f) {
    const Triangle t = triangle(xyz, faces, f);
    six_v += t[0].dot(t[1].cross(t[2]));
  }
  return six_v / 6;
}

HandMesh rest_mesh(const CopvkHandModel& model) {
  return pose_copvk_hand(model, std::vector<double>(45, 0.0));
}

// Uniform within `fraction` of each limit (the range scaled about the rest pose).
std::vector<double> random_pose(const CopvkHandModel& model, std::mt19937& rng, double fraction) {
  std::vector<double> theta(45);
  for (int i = 0; i < 45; ++i) {
    std::uniform_real_distribution<double> u(fraction * model.theta_min[i],
                                             fraction * model.theta_max[i]);
    theta[i] = u(rng);
  }
  return theta;
}

// --- Triangle-triangle intersection (Moller's interval test; coplanar pairs in 2D) -------------

bool same_strict_sign(const std::array<double, 3>& d) {
  return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
}

// Where the triangle crosses the other's plane, as an interval along the planes' common line:
// `p` are the vertices' projections on that line, `d` their signed distances to the plane.
std::array<double, 2> crossing_interval(const std::array<double, 3>& p,
                                        const std::array<double, 3>& d) {
  auto from_lone = [&](int lone, int a, int b) {
    const double ta = p[lone] + (p[a] - p[lone]) * d[lone] / (d[lone] - d[a]);
    const double tb = p[lone] + (p[b] - p[lone]) * d[lone] / (d[lone] - d[b]);
    return std::array<double, 2>{std::min(ta, tb), std::max(ta, tb)};
  };
  if (d[0] * d[1] > 0) return from_lone(2, 0, 1);
  if (d[0] * d[2] > 0) return from_lone(1, 0, 2);
  if (d[1] * d[2] > 0 || d[0] != 0) return from_lone(0, 1, 2);
  if (d[1] != 0) return from_lone(1, 0, 2);
  return from_lone(2, 0, 1);
}

double orient_2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double o1 = orient_2d(a, b, c), o2 = orient_2d(a, b, d);
  const double o3 = orient_2d(c, d, a), o4 = orient_2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  auto on_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                       double o) {
    return o == 0 && r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) &&
           r.y() >= std::min(p.y(), q.y()) && r.y() <= std::max(p.y(), q.y());
  };
  return on_segment(a, b, c, o1) || on_segment(a, b, d, o2) || on_segment(c, d, a, o3) ||
         on_segment(c, d, b, o4);
}

bool inside_2d(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& p) {
  const double a = orient_2d(t[0], t[1], p), b = orient_2d(t[1], t[2], p),
               c = orient_2d(t[2], t[0], p);
  return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
}

bool coplanar_overlap(const Triangle& P, const Triangle& Q, const Vec3& n) {
  int drop = 0;
  n.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  std::array<Eigen::Vector2d, 3> p, q;
  for (int k = 0; k < 3; ++k) {
    p[k] = {P[k][u], P[k][v]};
    q[k] = {Q[k][u], Q[k][v]};
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (segments_meet(p[a], p[(a + 1) % 3], q[b], q[(b + 1) % 3])) return true;
  return inside_2d(p, q[0]) || inside_2d(q, p[0]);
}

bool triangles_intersect(const Triangle& P, const Triangle& Q) {
  const Vec3 np = (P[1] - P[0]).cross(P[2] - P[0]);
  std::array<double, 3> dq;
  for (int k = 0; k < 3; ++k) dq[k] = np.dot(Q[k] - P[0]);
  if (same_strict_sign(dq)) return false;
  const Vec3 nq = (Q[1] - Q[0]).cross(Q[2] - Q[0]);
  std::array<double, 3> dp;
  for (int k = 0; k < 3; ++k) dp[k] = nq.dot(P[k] - Q[0]);
  if (same_strict_sign(dp)) return false;
  if (dq[0] == 0 && dq[1] == 0 && dq[2] == 0) return coplanar_overlap(P, Q, np);
  const Vec3 line = np.cross(nq);
  std::array<double, 3> pp, pq;
  for (int k = 0; k < 3; ++k) {
    pp[k] = line.dot(P[k]);
    pq[k] = line.dot(Q[k]);
  }
  const auto a = crossing_interval(pp, dp), b = crossing_interval(pq, dq);
  return a[0] <= b[1] && b[0] <= a[1];
}

bool share_vertex(std::span<const std::uint32_t> faces, std::size_t f, std::size_t g) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (faces[3 * f + a] == faces[3 * g + b]) return true;
  return false;
}

// Intersecting pairs among all pairs of faces that share no vertex. Pairs whose bounding boxes
// are apart cannot intersect; a sweep along x skips them, every other pair gets the exact test.
std::size_t self_intersections(const HandMesh& mesh) {
  const std::size_t F = mesh.faces.size() / 3;
  std::vector<Eigen::AlignedBox3d> box(F);
  for (std::size_t f = 0; f < F; ++f)
    for (const Vec3& p : triangle(mesh.vertices, mesh.faces, f)) box[f].extend(p);
  std::vector<std::size_t> order(F);
  for (std::size_t f = 0; f < F; ++f) order[f] = f;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return box[a].min().x() < box[b].min().x(); });
  std::size_t count = 0;
  for (std::size_t i = 0; i < F; ++i)
    for (std::size_t j = i + 1; j < F; ++j) {
      const std::size_t f = order[i], g = order[j];
      if (box[g].min().x() > box[f].max().x()) break;
      if (!box[f].intersects(box[g]) || share_vertex(mesh.faces, f, g)) continue;
      if (triangles_intersect(triangle(mesh.vertices, mesh.faces, f),
                              triangle(mesh.vertices, mesh.faces, g)))
        ++count;
    }
  return count;
}

// The generalised winding number of the mesh about p (1 inside, 0 outside), from the solid
// angles of its triangles (Van Oosterom and Strackee).
double winding_number(const HandMesh& mesh, const Vec3& p) {
  double solid = 0;
  for (std::size_t f = 0; f < mesh.faces.size() / 3; ++f) {
    Triangle t = triangle(mesh.vertices, mesh.faces, f);
    for (Vec3& v : t) v -= p;
    const double la = t[0].norm(), lb = t[1].norm(), lc = t[2].norm();
    const double numerator = t[0].dot(t[1].cross(t[2]));
    const double denominator =
        la * lb * lc + t[0].dot(t[1]) * lc + t[1].dot(t[2]) * la + t[2].dot(t[0]) * lb;
    solid += 2 * std::atan2(numerator, denominator);
  }
  return solid / (4 * std::numbers::pi);
}

Vec3 centroid(std::span<const double> xyz, const std::vector<std::uint32_t>& region) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t v : region) sum += point(xyz, v);
  return sum / double(region.size());
}

bool weighs_on(const SkinWeights& w, std::uint32_t joint) {
  for (int k = 0; k < 4; ++k)
    if (w.joint[k] == joint && w.weight[k] != 0) return true;
  return false;
}

bool on_thumb(const SkinWeights& w) {
  return weighs_on(w, 13) || weighs_on(w, 14) || weighs_on(w, 15);
}

}  // namespace

TEST_CASE("copvk hand: a closed, oriented, genus-0 2-manifold of about 800 vertices", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const std::size_t V = m.vertex_count(), F = m.faces.size() / 3;
  CHECK(V >= 700);
  CHECK(V <= 900);
  REQUIRE(m.faces.size() % 3 == 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> faces_at(V, 0);
  for (std::size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = m.faces[3 * f + k], b = m.faces[3 * f + (k + 1) % 3];
      REQUIRE(a < V);
      ++directed[{a, b}];
      ++faces_at[a];
    }
  std::size_t unpaired = 0;
  for (const auto& [edge, n] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++unpaired;
  }
  CHECK(unpaired == 0);
  const std::size_t E = directed.size() / 2;
  CHECK(long(V) - long(E) + long(F) == 2);
  CHECK(std::count(faces_at.begin(), faces_at.end(), 0) == 0);

  // Every vertex's faces form one fan (no pinched vertices).
  std::size_t pinched = 0;
  for (std::uint32_t v = 0; v < V; ++v) {
    std::map<std::uint32_t, std::uint32_t> next;
    for (std::size_t f = 0; f < F; ++f)
      for (int k = 0; k < 3; ++k)
        if (m.faces[3 * f + k] == v)
          next[m.faces[3 * f + (k + 1) % 3]] = m.faces[3 * f + (k + 2) % 3];
    std::uint32_t at = next.begin()->first;
    int steps = 0;
    do {
      at = next.count(at) ? next[at] : V;
      ++steps;
    } while (at != next.begin()->first && at != V && steps <= faces_at[v]);
    if (steps != faces_at[v] || at == V) ++pinched;
  }
  CHECK(pinched == 0);

  double smallest_area = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < F; ++f) {
    const Triangle t = triangle(m.rest_vertices, m.faces, f);
    smallest_area = std::min(smallest_area, 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm());
  }
  CHECK(smallest_area > 1e-7);  // 0.1 mm^2
}

TEST_CASE("copvk hand: outward orientation for both sides", "[hand]") {
  const double right = signed_volume(right_hand().rest_vertices, right_hand().faces);
  const double left = signed_volume(left_hand().rest_vertices, left_hand().faces);
  CHECK(right > 0.0002);  // 200 ml
  CHECK(left == Approx(right).epsilon(1e-12));
}

TEST_CASE("copvk hand: no self-intersection at rest, in the grasps and in random poses", "[hand]") {
  const CopvkHandModel& m = right_hand();
  CHECK(self_intersections(rest_mesh(m)) == 0);
  CHECK(self_intersections(pose_copvk_hand(m, copvk_hand_pose_open())) == 0);
  for (double closure : {0.0, 0.5, 1.0}) {
    INFO("power grasp closure " << closure);
    CHECK(self_intersections(pose_copvk_hand(m, copvk_hand_pose_power_grasp(closure))) == 0);
  }
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    INFO("random pose " << k);
    CHECK(self_intersections(pose_copvk_hand(m, random_pose(m, rng, 0.6))) == 0);
  }
}

TEST_CASE("copvk hand: the intersection test finds crossing and touching triangles", "[hand]") {
  const Triangle a = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  CHECK(triangles_intersect(a, {Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.3, 0.1, 1)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(2, 2, -1), Vec3(2, 2, 1), Vec3(3, 1, 1)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(0, 0, 0.1), Vec3(1, 0, 0.1), Vec3(0, 1, 0.2)}));
  CHECK(triangles_intersect(a, {Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0), Vec3(1.5, 0, 0)}));
  CHECK_FALSE(triangles_intersect(a, {Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(2, 1, 0)}));
  // An index finger folded back on itself at the PIP, far past its limit, is found.
  std::vector<double> theta(45, 0.0);
  theta[4] = 3.0;
  CHECK(self_intersections(pose_copvk_hand(right_hand(), theta)) > 0);
}

TEST_CASE("copvk hand: adult proportions", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const Vec3 middle_tip = point(m.rest_vertices, m.tip_vertices[2]);
  CHECK(middle_tip.norm() >= 0.18);
  CHECK(middle_tip.norm() <= 0.19);
  CHECK(std::abs(middle_tip.y()) < 1e-9);  // +x runs from the wrist through the middle finger

  // Across the knuckles: the vertices within 1 cm (along x) of the fingers' MCP joints, thumb
  // left out.
  double mcp_x = 0;
  for (int j : {1, 4, 7, 10}) mcp_x += m.joint_positions[j][0] / 4;
  double lo = 1, hi = -1;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (on_thumb(m.skin[v]) || std::abs(m.rest_vertices[3 * v] - mcp_x) > 0.01) continue;
    lo = std::min(lo, m.rest_vertices[3 * v + 1]);
    hi = std::max(hi, m.rest_vertices[3 * v + 1]);
  }
  CHECK(hi - lo >= 0.075);
  CHECK(hi - lo <= 0.095);

  // The thumb (its MCP to its tip) is shorter than the index (MCP to tip), and on the +y side.
  const Vec3 thumb_tip = point(m.rest_vertices, m.tip_vertices[0]);
  const Vec3 index_tip = point(m.rest_vertices, m.tip_vertices[1]);
  const Vec3 thumb_mcp(m.joint_positions[14].data()), index_mcp(m.joint_positions[1].data());
  CHECK((thumb_tip - thumb_mcp).norm() < (index_tip - index_mcp).norm());
  CHECK(thumb_tip.y() > index_tip.y());
}

TEST_CASE("copvk hand: skinning", "[hand]") {
  const CopvkHandModel& m = right_hand();
  REQUIRE(m.skin.size() == m.vertex_count());
  for (const SkinWeights& w : m.skin) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      CHECK(w.joint[k] < 16);
      CHECK(w.weight[k] >= 0);
      sum += w.weight[k];
    }
    CHECK(std::abs(sum - 1) <= 1e-12);
  }

  const HandMesh rest = rest_mesh(m);
  double worst = 0;
  for (std::size_t i = 0; i < rest.vertices.size(); ++i)
    worst = std::max(worst, std::abs(rest.vertices[i] - m.rest_vertices[i]));
  CHECK(worst <= 1e-12);

  SECTION("posing the middle DIP moves only the vertices it weighs on") {
    std::vector<double> theta(45, 0.0);
    theta[3 * 5 + 1] = 1.0;  // joint 6 flexion
    theta[3 * 5 + 2] = 0.04;
    const HandMesh posed = pose_copvk_hand(m, theta);
    std::size_t moved = 0, moved_without_weight = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const double d = (point(posed.vertices, v) - point(rest.vertices, v)).norm();
      if (weighs_on(m.skin[v], 6)) {
        moved += d > 1e-3;
      } else if (d != 0) {
        ++moved_without_weight;
      }
    }
    CHECK(moved_without_weight == 0);
    CHECK(moved >= 20);
  }

  SECTION("flexing the index MCP curls the index toward the palm") {
    std::vector<double> theta(45, 0.0);
    theta[1] = 1.0;
    const HandMesh posed = pose_copvk_hand(m, theta);
    const Vec3 before = point(rest.vertices, m.tip_vertices[1]);
    const Vec3 after = point(posed.vertices, m.tip_vertices[1]);
    CHECK(after.z() < before.z() - 0.05);
    CHECK(after.x() < before.x());
    // The posed MCP joint frame is the rest frame turned by 1 rad about its own y axis.
    const auto G = copvk_hand_joint_transforms(m, theta);
    const Eigen::Matrix3d F =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.joint_frames[1].data());
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = G[1][4 * r + c];
    const Eigen::Matrix3d expected = F * Eigen::AngleAxisd(1.0, Vec3::UnitY()).toRotationMatrix();
    CHECK((R - expected).norm() < 1e-12);
    CHECK(std::abs(G[1][3] - m.joint_positions[1][0]) < 1e-12);
  }
}

TEST_CASE("copvk hand: rest frames are rotations along the bones", "[hand]") {
  const CopvkHandModel& m = right_hand();
  CHECK(m.parents == std::array<int, 16>{-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14});
  for (int j = 0; j < 16; ++j) {
    const Eigen::Matrix3d F =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.joint_frames[j].data());
    CHECK((F.transpose() * F - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(F.determinant() == Approx(1.0).epsilon(1e-12));
  }
  // Local x points from each joint toward its child (or the tip).
  const std::array<std::pair<int, int>, 10> bones = {
      {{1, 2}, {2, 3}, {4, 5}, {5, 6}, {7, 8}, {8, 9}, {10, 11}, {11, 12}, {13, 14}, {14, 15}}};
  for (auto [j, child] : bones) {
    const Vec3 along = Vec3(m.joint_positions[child].data()) - Vec3(m.joint_positions[j].data());
    const Vec3 x(m.joint_frames[j][0], m.joint_frames[j][3], m.joint_frames[j][6]);
    CHECK(x.dot(along.normalized()) > 0.999);
  }
}

TEST_CASE("copvk hand: the left hand mirrors the right", "[hand]") {
  const CopvkHandModel &r = right_hand(), &l = left_hand();
  REQUIRE(l.rest_vertices.size() == r.rest_vertices.size());
  const std::array<double, 3> mirror = {1, -1, 1};
  for (std::size_t i = 0; i < r.rest_vertices.size(); ++i)
    REQUIRE(l.rest_vertices[i] == mirror[i % 3] * r.rest_vertices[i]);
  for (std::size_t f = 0; f < r.faces.size(); f += 3) {
    REQUIRE(l.faces[f] == r.faces[f]);
    REQUIRE(l.faces[f + 1] == r.faces[f + 2]);
    REQUIRE(l.faces[f + 2] == r.faces[f + 1]);
  }
  CHECK(l.contact_regions == r.contact_regions);

  std::mt19937 rng(5);
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> theta = random_pose(r, rng, 1.0);
    const HandMesh pr = pose_copvk_hand(r, theta), pl = pose_copvk_hand(l, theta);
    double worst = 0;
    for (std::size_t i = 0; i < pr.vertices.size(); ++i)
      worst = std::max(worst, std::abs(pl.vertices[i] - mirror[i % 3] * pr.vertices[i]));
    CHECK(worst <= 1e-12);
    CHECK(signed_volume(pl.vertices, pl.faces) > 0);
    CHECK(signed_volume(pl.vertices, pl.faces) ==
          Approx(signed_volume(pr.vertices, pr.faces)).epsilon(1e-9));
  }

  // The same flexion curls both index fingers toward their palms (-z), and the same positive
  // abduction turns both toward their thumbs (+y right, -y left).
  std::vector<double> theta(45, 0.0);
  theta[2] = 0.3;
  const Vec3 rt = point(pose_copvk_hand(r, theta).vertices, r.tip_vertices[1]);
  const Vec3 lt = point(pose_copvk_hand(l, theta).vertices, l.tip_vertices[1]);
  CHECK(rt.y() > point(r.rest_vertices, r.tip_vertices[1]).y() + 0.01);
  CHECK(lt.y() < point(l.rest_vertices, l.tip_vertices[1]).y() - 0.01);
}

TEST_CASE("copvk hand: contact regions", "[hand]") {
  const CopvkHandModel& m = right_hand();
  const HandMesh rest = rest_mesh(m);
  REQUIRE(rest.contact_regions.size() == 8);
  CHECK(rest.fingertip_regions == 5);
  std::set<std::uint32_t> seen;
  std::size_t listed = 0;
  for (const auto& region : rest.contact_regions) {
    CHECK_FALSE(region.empty());
    for (std::uint32_t v : region) CHECK(v < m.vertex_count());
    seen.insert(region.begin(), region.end());
    listed += region.size();
  }
  CHECK(seen.size() == listed);  // disjoint

  for (int r = 0; r < 5; ++r) {
    INFO("fingertip region " << r);
    const auto& region = rest.contact_regions[r];
    CHECK(region.size() >= 8);
    CHECK(region.size() <= 20);
    const Vec3 tip = point(rest.vertices, m.tip_vertices[r]);
    CHECK((centroid(rest.vertices, region) - tip).norm() < 0.025);
    CHECK(std::count(region.begin(), region.end(), m.tip_vertices[r]) == 1);
  }
  for (int r : kFingerTipRegions) {
    INFO("fingertip region " << r);
    Vec3 mean = Vec3::Zero();
    for (std::uint32_t v : rest.contact_regions[r]) mean += normal(rest, v);
    CHECK(mean.normalized().z() < -0.5);
  }
  // The thumb's pad faces the way its IP flexes it (local -z), toward the index side (-y).
  Vec3 thumb_mean = Vec3::Zero();
  for (std::uint32_t v : rest.contact_regions[0]) thumb_mean += normal(rest, v);
  const Vec3 thumb_flexes_toward(-m.joint_frames[15][2], -m.joint_frames[15][5],
                                 -m.joint_frames[15][8]);
  CHECK(thumb_mean.normalized().dot(thumb_flexes_toward) > 0.5);
  CHECK(thumb_mean.y() < 0);

  for (int r = 5; r < 8; ++r) {
    INFO("palm region " << r);
    const auto& region = rest.contact_regions[r];
    CHECK(region.size() >= 10);
    CHECK(region.size() <= 30);
    for (std::uint32_t v : region) {
      CHECK(m.skin[v].joint[0] == 0);
      CHECK(m.skin[v].weight[0] == 1.0);
      CHECK(normal(rest, v).z() < -0.5);
      CHECK(rest.vertices[3 * v + 2] < -0.005);
    }
  }
}

TEST_CASE("copvk hand: limits, named poses and bad input", "[hand]") {
  const CopvkHandModel& m = right_hand();
  for (int i = 0; i < 45; ++i) {
    CHECK(m.theta_min[i] <= 0);
    CHECK(m.theta_max[i] >= 0);
    CHECK(m.theta_min[i] < m.theta_max[i]);
  }
  // MCP flexion, PIP and DIP ranges (MANO order: index, middle, pinky, ring).
  for (int finger = 0; finger < 4; ++finger) {
    const int mcp = 9 * finger, pip = mcp + 3, dip = mcp + 6;
    CHECK(m.theta_min[mcp + 1] == Approx(-0.35));
    CHECK(m.theta_max[mcp + 1] == Approx(1.6));
    CHECK(m.theta_max[pip + 1] == Approx(1.9));
    CHECK(m.theta_max[dip + 1] == Approx(1.4));
    for (int c : {0, 2}) {
      CHECK(m.theta_max[pip + c] <= 0.05);
      CHECK(m.theta_max[dip + c] <= 0.05);
    }
  }

  std::vector<double> theta(45);
  for (int i = 0; i < 45; ++i)
    theta[i] = i % 3 == 0 ? 5.0 : (i % 3 == 1 ? -5.0 : 0.5 * m.theta_max[i]);
  const std::vector<double> clamped = clamp_to_limits(m, theta);
  for (int i = 0; i < 45; ++i) {
    if (i % 3 == 0) CHECK(clamped[i] == m.theta_max[i]);
    if (i % 3 == 1) CHECK(clamped[i] == m.theta_min[i]);
    if (i % 3 == 2) CHECK(clamped[i] == theta[i]);
  }

  auto within_limits = [&](const std::vector<double>& pose) {
    REQUIRE(pose.size() == 45);
    return clamp_to_limits(m, pose) == pose;
  };
  CHECK(within_limits(copvk_hand_pose_open()));
  for (double closure : {0.0, 0.25, 0.5, 0.75, 1.0})
    CHECK(within_limits(copvk_hand_pose_power_grasp(closure)));
  CHECK(copvk_hand_pose_power_grasp(0.0) == copvk_hand_pose_open());
  CHECK_THROWS_MATCHES(copvk_hand_pose_power_grasp(1.5), copvk::Error, invalid_input());

  CHECK_THROWS_MATCHES(pose_copvk_hand(m, std::vector<double>(44, 0.0)), copvk::Error,
                       invalid_input());
  CHECK_THROWS_MATCHES(pose_copvk_hand(m, std::vector<double>(46, 0.0)), copvk::Error,
                       invalid_input());
  std::vector<double> bad(45, 0.0);
  bad[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_MATCHES(pose_copvk_hand(m, bad), copvk::Error, invalid_input());
  CHECK_THROWS_MATCHES(clamp_to_limits(m, bad), copvk::Error, invalid_input());
  bad[7] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_MATCHES(copvk_hand_joint_transforms(m, bad), copvk::Error, invalid_input());
}

TEST_CASE("copvk hand: the power grasp wraps a 7.5 cm cylinder", "[hand]") {
  // A cylinder along y resting against the distal palm: the fingertip pads lie on its surface
  // and no vertex sinks far into it.
  constexpr double radius = 0.0375;
  const CopvkHandModel& m = right_hand();
  const HandMesh grasp = pose_copvk_hand(m, copvk_hand_pose_power_grasp(1.0));
  const Vec3 palm = centroid(grasp.vertices, grasp.contact_regions[5]);
  const Eigen::Vector2d axis(palm.x(), palm.z() - radius);
  auto depth = [&](const Vec3& p) {
    return radius - (Eigen::Vector2d(p.x(), p.z()) - axis).norm();
  };
  for (int r = 0; r < 5; ++r) {
    INFO("fingertip region " << r);
    CHECK(std::abs(depth(centroid(grasp.vertices, grasp.contact_regions[r]))) < 0.01);
  }
  double deepest = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    deepest = std::max(deepest, depth(point(grasp.vertices, v)));
  CHECK(deepest < 0.008);
  // Open, the pads are well away from it.
  const HandMesh open = pose_copvk_hand(m, copvk_hand_pose_power_grasp(0.0));
  CHECK(-depth(centroid(open.vertices, open.contact_regions[2])) > 0.03);
}

TEST_CASE("copvk hand: normals are unit and point outward", "[hand]") {
  const CopvkHandModel& m = right_hand();
  for (const HandMesh& mesh : {rest_mesh(m), pose_copvk_hand(m, copvk_hand_pose_power_grasp(1.0)),
                               rest_mesh(left_hand())}) {
    REQUIRE(mesh.normals.size() == mesh.vertices.size());
    std::size_t wrong = 0;
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const Vec3 n = normal(mesh, v), p = point(mesh.vertices, v);
      CHECK(std::abs(n.norm() - 1) < 1e-5);
      // Just outside along the normal the winding number is 0, just inside it is 1.
      const bool outward =
          winding_number(mesh, p + 5e-4 * n) < 0.5 && winding_number(mesh, p - 5e-4 * n) > 0.5;
      wrong += !outward;
    }
    CHECK(wrong == 0);
  }
}
