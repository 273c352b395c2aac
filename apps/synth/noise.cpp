#include "synth/noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "copvk/engine/error.h"

namespace copvk::synth {

NoiseLevel parse_noise_level(const std::string& name) {
  if (name == "none") return NoiseLevel::None;
  if (name == "low") return NoiseLevel::Low;
  if (name == "default") return NoiseLevel::Default;
  if (name == "high") return NoiseLevel::High;
  fail_input("synth: --noise \"" + name + "\": expected none, low, default or high");
}

const char* noise_level_name(NoiseLevel level) {
  switch (level) {
    case NoiseLevel::None:
      return "none";
    case NoiseLevel::Low:
      return "low";
    case NoiseLevel::Default:
      return "default";
    case NoiseLevel::High:
      return "high";
  }
  return "?";
}

NoiseSettings noise_settings(NoiseLevel level) {
  switch (level) {
    case NoiseLevel::None:
      return {};
    case NoiseLevel::Low:
      return {0.004, 2, 0.04, 0.01, 1, 0.2, 0.002, 0.2, 0.02, 0.02};
    case NoiseLevel::Default:
      return {0.01, 5, 0.08, 0.03, 2, 0.5, 0.005, 0.5, 0.05, 0.04};
    case NoiseLevel::High:
      return {0.02, 10, 0.15, 0.08, 3, 1.0, 0.01, 1.0, 0.1, 0.08};
  }
  return {};
}

const std::vector<double>& CorrelatedNoise::next(Random& random) {
  const double innovation = sigma_ * std::sqrt(1 - rho_ * rho_);
  for (double& x : state_)
    x = started_ ? rho_ * x + innovation * random.normal() : sigma_ * random.normal();
  started_ = true;
  return state_;
}

Pose perturbed(const Pose& pose, const double* t, const double* r) {
  const Eigen::Vector3d rv(r[0], r[1], r[2]);
  Pose d = Pose::Identity();
  if (rv.norm() > 0) d.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  d.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return pose * d;
}

namespace {

// Chamfer (3-4) distance in pixels from each pixel to the nearest pixel of the other label,
// positive inside the mask, capped at `cap`.
std::vector<double> signed_boundary_distance(const std::vector<std::uint8_t>& mask, int w, int h,
                                             double cap) {
  std::vector<double> out(mask.size());
  for (int label = 0; label < 2; ++label) {
    std::vector<double> d(mask.size());
    for (std::size_t i = 0; i < mask.size(); ++i)
      d[i] = (mask[i] != 0) == (label == 1) ? 3 * cap : 0;
    const auto relax = [&](int x, int y, int dx, int dy, double cost) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) return;
      double& here = d[std::size_t(y) * w + x];
      here = std::min(here, d[std::size_t(ny) * w + nx] + cost);
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        relax(x, y, -1, 0, 3), relax(x, y, 0, -1, 3), relax(x, y, -1, -1, 4), relax(x, y, 1, -1, 4);
      }
    for (int y = h - 1; y >= 0; --y)
      for (int x = w - 1; x >= 0; --x) {
        relax(x, y, 1, 0, 3), relax(x, y, 0, 1, 3), relax(x, y, 1, 1, 4), relax(x, y, -1, 1, 4);
      }
    for (std::size_t i = 0; i < mask.size(); ++i)
      if ((mask[i] != 0) == (label == 1)) out[i] = (label == 1 ? 1 : -1) * std::min(cap, d[i] / 3);
  }
  return out;
}

// A Poisson-distributed count by inversion (at most 20).
int poisson(double mean, Random& random) {
  const double u = random.uniform();
  double p = std::exp(-mean), cdf = p;
  int k = 0;
  while (u > cdf && k < 20) {
    ++k;
    p *= mean / k;
    cdf += p;
  }
  return k;
}

}  // namespace

void perturb_mask(std::vector<std::uint8_t>& mask, int w, int h, double amplitude_px,
                  double holes_per_frame, Random& random) {
  if (amplitude_px > 0) {
    constexpr int kCell = 12;  // pixels between the random field's lattice points
    const int gw = w / kCell + 2, gh = h / kCell + 2;
    std::vector<double> lattice(std::size_t(gw) * gh);
    for (double& v : lattice) v = random.uniform(-1, 1);
    const auto field = [&](int x, int y) {
      const double fx = double(x) / kCell, fy = double(y) / kCell;
      const int ix = int(fx), iy = int(fy);
      const double ax = fx - ix, ay = fy - iy;
      const auto at = [&](int i, int j) { return lattice[std::size_t(j) * gw + i]; };
      return (1 - ay) * ((1 - ax) * at(ix, iy) + ax * at(ix + 1, iy)) +
             ay * ((1 - ax) * at(ix, iy + 1) + ax * at(ix + 1, iy + 1));
    };
    // Only pixels within the cap of the mask can change: work on its box with that margin.
    const double cap = amplitude_px + 2;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (mask[std::size_t(y) * w + x]) {
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
    if (x1 < 0) return;
    const int margin = int(std::ceil(cap)) + 1;
    x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
    x1 = std::min(w - 1, x1 + margin), y1 = std::min(h - 1, y1 + margin);
    const int bw = x1 - x0 + 1, bh = y1 - y0 + 1;
    std::vector<std::uint8_t> box(std::size_t(bw) * bh);
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x)
        box[std::size_t(y) * bw + x] = mask[std::size_t(y + y0) * w + x + x0];
    const auto sd = signed_boundary_distance(box, bw, bh, cap);
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x)
        mask[std::size_t(y + y0) * w + x + x0] =
            sd[std::size_t(y) * bw + x] + amplitude_px * field(x + x0, y + y0) > 0 ? 1 : 0;
  }
  std::vector<std::size_t> inside;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) inside.push_back(i);
  if (inside.size() < 200 || holes_per_frame <= 0) return;
  const int holes = poisson(holes_per_frame, random);
  for (int k = 0; k < holes; ++k) {
    const std::size_t c = inside[random.below(inside.size())];
    const int cx = int(c % w), cy = int(c / w);
    const double r = random.uniform(1.5, 4.0);
    for (int y = std::max(0, cy - 5); y <= std::min(h - 1, cy + 5); ++y)
      for (int x = std::max(0, cx - 5); x <= std::min(w - 1, cx + 5); ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) mask[std::size_t(y) * w + x] = 0;
  }
}

io::TriangleMesh instance_of(const io::TriangleMesh& templ, const NoiseSettings& noise,
                             Random& random) {
  io::TriangleMesh out = templ;
  const double sx = 1 + noise.instance_scale * random.normal(),
               sy = 1 + noise.instance_scale * random.normal(),
               sz = 1 + noise.instance_scale * random.normal();
  const double bulge = noise.instance_bulge * random.normal();
  float z_lo = std::numeric_limits<float>::infinity(), z_hi = -z_lo;
  for (std::size_t i = 2; i < out.vertices.size(); i += 3) {
    z_lo = std::min(z_lo, out.vertices[i]);
    z_hi = std::max(z_hi, out.vertices[i]);
  }
  const double height = std::max(1e-6f, z_hi - z_lo);
  for (std::size_t i = 0; i < out.vertices.size(); i += 3) {
    const double u = (out.vertices[i + 2] - z_lo) / height;
    const double radial = 1 + bulge * std::sin(std::numbers::pi * u);
    out.vertices[i] = float(out.vertices[i] * sx * radial);
    out.vertices[i + 1] = float(out.vertices[i + 1] * sy * radial);
    out.vertices[i + 2] = float(z_lo + (out.vertices[i + 2] - z_lo) * sz);
  }
  return out;
}

}  // namespace copvk::synth
