#include "copvk/optim/solver/grasp_priors.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace copvk {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr int kRestarts = 8;
constexpr int kMaxIterations = 100;
constexpr std::uint64_t kSeed = 1;

// SplitMix64 (Steele et al. 2014): the same numbers on every standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);  // angle in [0, pi]
  return aa.angle() * aa.axis();
}

// The same rotation the other way round: by 2 pi - a about -u.
Vector3d other_vector(const Vector3d& v) {
  const double a = v.norm();
  return a > 0 ? Vector3d(v * ((a - 2 * kPi) / a)) : v;
}

Vector3d wrap_into_ball(const Vector3d& v) { return v.norm() > kPi ? other_vector(v) : v; }

struct Sample {
  Vector3d v, other;
};

struct Nearest {
  std::size_t cluster = 0;
  bool other = false;  // the centroid is nearer `other` than `v`
  double squared = std::numeric_limits<double>::infinity();
};

Nearest nearest(const Sample& s, const std::vector<Vector3d>& centroids) {
  Nearest best;
  for (std::size_t c = 0; c < centroids.size(); ++c) {
    const double dv = (s.v - centroids[c]).squaredNorm();
    const double dother = (s.other - centroids[c]).squaredNorm();
    const double d = std::min(dv, dother);
    if (d < best.squared) best = {c, dother < dv, d};
  }
  return best;
}

// k-means++: each next centre a sample drawn with probability proportional to its squared
// distance from the centres so far; fewer than k when the samples run out of distinct ones.
std::vector<Vector3d> seed_centroids(const std::vector<Sample>& samples, std::size_t k,
                                     SplitMix64& random) {
  std::vector<Vector3d> centroids{
      samples[std::min(samples.size() - 1, std::size_t(random.uniform() * samples.size()))].v};
  std::vector<double> d2(samples.size());
  while (centroids.size() < k) {
    double total = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
      total += d2[i] = nearest(samples[i], centroids).squared;
    if (!(total > 0)) break;
    const double target = random.uniform() * total;
    std::size_t pick = 0;
    double cumulative = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (d2[i] == 0) continue;
      pick = i;  // the last candidate, should rounding leave the sum short of the target
      cumulative += d2[i];
      if (cumulative > target) break;
    }
    centroids.push_back(samples[pick].v);
  }
  return centroids;
}

struct Clustering {
  std::vector<std::size_t> assignment;
  double inertia = std::numeric_limits<double>::infinity();
};

Clustering lloyd(const std::vector<Sample>& samples, std::vector<Vector3d> centroids) {
  Clustering out;
  out.assignment.assign(samples.size(), centroids.size());
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    bool changed = false;
    std::vector<Vector3d> sums(centroids.size(), Vector3d::Zero());
    std::vector<std::size_t> counts(centroids.size(), 0);
    out.inertia = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Nearest n = nearest(samples[i], centroids);
      changed |= n.cluster != out.assignment[i];
      out.assignment[i] = n.cluster;
      out.inertia += n.squared;
      sums[n.cluster] += n.other ? samples[i].other : samples[i].v;
      ++counts[n.cluster];
    }
    if (!changed) break;
    for (std::size_t c = 0; c < centroids.size(); ++c)
      if (counts[c] > 0) centroids[c] = wrap_into_ball(sums[c] / double(counts[c]));
  }
  return out;
}

// Super-Fibonacci unit quaternions (Alexa 2022): s_i = i + 1/2, r = sqrt(s/n),
// R = sqrt(1 - s/n), angles 2 pi s / sqrt(2) and 2 pi s / psi with psi^4 = psi + 4.
std::vector<Eigen::Vector4d> super_fibonacci(std::size_t n) {
  constexpr double kPsi = 1.533751168755204288118041;
  std::vector<Eigen::Vector4d> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = double(i) + 0.5, r = std::sqrt(s / double(n)),
                 r2 = std::sqrt(1 - s / double(n));
    const double alpha = 2 * kPi * s / std::numbers::sqrt2, beta = 2 * kPi * s / kPsi;
    out[i] = {r * std::sin(alpha), r * std::cos(alpha), r2 * std::sin(beta), r2 * std::cos(beta)};
  }
  return out;
}

// |cos| of half the angle between two rotations as unit quaternions: larger is nearer.
double closeness(const Eigen::Vector4d& a, const Eigen::Vector4d& b) { return std::abs(a.dot(b)); }

double largest_closeness(const std::vector<Eigen::Vector4d>& q) {
  double out = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j) out = std::max(out, closeness(q[i], q[j]));
  return out;
}

// Moves unit quaternions apart by normalised gradient steps on sum_{i<j} (q_i . q_j)^(2p), which
// tends to the largest |q_i . q_j| as p grows; returns the most spread configuration seen.
std::vector<Eigen::Vector4d> spread_apart(std::vector<Eigen::Vector4d> q) {
  constexpr int kSteps = 500;
  constexpr double kStep = 0.01;  // the largest move per step, radians on S^3
  std::vector<Eigen::Vector4d> best = q;
  double best_closeness = largest_closeness(q);
  for (int p : {4, 8, 16, 32, 64, 128, 256}) {
    for (int step = 0; step < kSteps; ++step) {
      std::vector<Eigen::Vector4d> gradient(q.size(), Eigen::Vector4d::Zero());
      double largest = 0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        for (std::size_t j = 0; j < q.size(); ++j)
          if (j != i) gradient[i] += 2.0 * p * std::pow(q[i].dot(q[j]), 2 * p - 1) * q[j];
        gradient[i] -= gradient[i].dot(q[i]) * q[i];
        largest = std::max(largest, gradient[i].norm());
      }
      if (!(largest > 0)) break;
      for (std::size_t i = 0; i < q.size(); ++i)
        q[i] = (q[i] - (kStep / largest) * gradient[i]).normalized();
      if (const double c = largest_closeness(q); c < best_closeness) {
        best_closeness = c;
        best = q;
      }
    }
  }
  return best;
}

}  // namespace

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

std::vector<GraspPrior> cluster_grasps(std::span<const ObjectInHand> in, std::size_t k) {
  if (in.empty() || k == 0) return {};
  std::vector<Sample> samples;
  for (const ObjectInHand& s : in) {
    const Vector3d v = rotation_vector(s.rotation);
    samples.push_back({v, other_vector(v)});
  }
  SplitMix64 random(kSeed);
  Clustering best;
  for (int restart = 0; restart < kRestarts; ++restart) {
    Clustering c = lloyd(samples, seed_centroids(samples, k, random));
    if (c.inertia < best.inertia) best = std::move(c);
  }
  std::vector<GraspPrior> priors(k);
  std::vector<Eigen::Matrix3d> rotation_sums(k, Eigen::Matrix3d::Zero());
  std::vector<std::size_t> first_member(k, in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::size_t c = best.assignment[i];
    rotation_sums[c] += in[i].rotation;
    priors[c].pose.translation += in[i].translation;
    ++priors[c].members;
    first_member[c] = std::min(first_member[c], i);
  }
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < k; ++c) {
    if (priors[c].members == 0) continue;
    priors[c].pose.rotation = nearest_rotation(rotation_sums[c]);
    priors[c].pose.translation /= double(priors[c].members);
    order.push_back(c);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (priors[a].members != priors[b].members) return priors[a].members > priors[b].members;
    return first_member[a] < first_member[b];
  });
  std::vector<GraspPrior> out;
  for (std::size_t c : order) out.push_back(priors[c]);
  return out;
}

std::vector<Eigen::Matrix3d> so3_spread(std::size_t n) {
  if (n == 0) return {};
  const std::vector<Eigen::Vector4d> candidates = super_fibonacci(4096);
  std::vector<Eigen::Vector4d> picks{Eigen::Vector4d(0, 0, 0, 1)};
  std::vector<double> to_picks(candidates.size());  // closeness to the nearest pick
  for (std::size_t c = 0; c < candidates.size(); ++c)
    to_picks[c] = closeness(candidates[c], picks[0]);
  while (picks.size() < n) {
    const std::size_t c =
        std::size_t(std::min_element(to_picks.begin(), to_picks.end()) - to_picks.begin());
    picks.push_back(candidates[c]);
    for (std::size_t j = 0; j < candidates.size(); ++j)
      to_picks[j] = std::max(to_picks[j], closeness(candidates[j], candidates[c]));
  }
  picks = spread_apart(std::move(picks));
  std::vector<Eigen::Matrix3d> out;
  for (const Eigen::Vector4d& q : picks)
    out.push_back(Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix());
  return out;
}

std::vector<GraspPrior> fallback_grasps(const Eigen::Vector3d& object_centre,
                                        const Eigen::Vector3d& palm_centre, std::size_t n) {
  std::vector<GraspPrior> out;
  for (const Eigen::Matrix3d& r : so3_spread(n))
    out.push_back({{r, palm_centre - r * object_centre}, 0});
  return out;
}

}  // namespace copvk
