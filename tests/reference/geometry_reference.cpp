#include "reference/geometry_reference.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace copvk::reference {
namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 at(const std::vector<double>& v, std::size_t i) {
  return {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
}
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
void add(std::vector<double>& v, std::size_t i, Vec3 g, double s) {
  v[3 * i] += s * g.x;
  v[3 * i + 1] += s * g.y;
  v[3 * i + 2] += s * g.z;
}
double sgn(double x) { return double(x > 0) - double(x < 0); }

// Indices of the `count` smallest distances, ties to the lower index.
std::vector<std::size_t> nearest(const std::vector<double>& d, std::size_t count) {
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return d[a] < d[b]; });
  order.resize(std::min(count, order.size()));
  return order;
}

}  // namespace

GeometryValue geometry_energies(const GeometryScene& s) {
  const std::size_t K = s.inits, T = s.frames, V = s.vertices, C = s.contact_count();
  GeometryValue out;
  out.stable_grasp.assign(K, 0);
  out.push.assign(K, 0);
  out.pull.assign(K, 0);
  for (auto* g : {&out.grad_stable_grasp, &out.grad_push, &out.grad_pull, &out.grad_pull_normals})
    g->assign(K * T * V * 3, 0);
  auto vertex = [&](std::size_t k, std::size_t t, std::size_t v) { return (k * T + t) * V + v; };

  for (std::size_t k = 0; k < K; ++k) {
    // E_SG: sum_t1 lambda(t1) mean_{t2, c, v} |D[t1,c,v] - D[t2,c,v]|, all T x T pairs.
    if (C > 0) {
      const double mean = 1.0 / double(T * C * V);
      std::vector<double> D(T);
      for (std::size_t c = 0; c < C; ++c)
        for (std::size_t v = 0; v < V; ++v) {
          for (std::size_t t = 0; t < T; ++t) {
            Vec3 e = at(s.posed, vertex(k, t, v)) - at(s.contacts, t * C + c);
            D[t] = dot(e, e);
          }
          for (std::size_t i = 0; i < T; ++i)
            for (std::size_t j = 0; j < T; ++j) {
              const double w = s.frame_weights[i] * mean;
              out.stable_grasp[k] += w * std::abs(D[i] - D[j]);
              const double g = w * sgn(D[i] - D[j]);  // d/dD_i, and -g d/dD_j
              Vec3 ei = at(s.posed, vertex(k, i, v)) - at(s.contacts, i * C + c);
              Vec3 ej = at(s.posed, vertex(k, j, v)) - at(s.contacts, j * C + c);
              add(out.grad_stable_grasp, vertex(k, i, v), ei, 2 * g);
              add(out.grad_stable_grasp, vertex(k, j, v), ej, -2 * g);
            }
        }
    }
    for (std::size_t t = 0; t < T; ++t) {
      const double lambda = s.frame_weights[t];
      // E_push: 0.1 lambda mean_v relu(-mean_{3 nearest contacts} (o - h) . n_h).
      if (C > 0)
        for (std::size_t v = 0; v < V; ++v) {
          Vec3 o = at(s.posed, vertex(k, t, v));
          std::vector<double> d(C);
          for (std::size_t c = 0; c < C; ++c) {
            Vec3 e = o - at(s.contacts, t * C + c);
            d[c] = dot(e, e);
          }
          auto near = nearest(d, 3);
          double score = 0;
          Vec3 normal_sum{0, 0, 0};
          for (auto c : near) {
            Vec3 n = at(s.contact_normals, t * C + c);
            score += dot(o - at(s.contacts, t * C + c), n);
            normal_sum = {normal_sum.x + n.x, normal_sum.y + n.y, normal_sum.z + n.z};
          }
          score /= double(near.size());
          const double w = 0.1 * lambda / double(V);
          if (score <= 0) {
            out.push[k] += w * -score;
            add(out.grad_push, vertex(k, t, v), normal_sum, -w / double(near.size()));
          }
        }
      // E_pull: 0.1 lambda mean over fingertip regions of min_{h in region} |(h - o_nn) . n_nn|.
      const std::size_t R = s.fingertip_regions;
      for (std::size_t r = 0; r < R; ++r) {
        double best = INFINITY, best_q = 0;
        std::size_t best_v = 0;
        Vec3 best_arm{0, 0, 0};
        for (std::size_t c = s.region_offsets[r]; c < s.region_offsets[r + 1]; ++c) {
          Vec3 h = at(s.contacts, t * C + c);
          std::vector<double> d(V);
          for (std::size_t v = 0; v < V; ++v) {
            Vec3 e = h - at(s.posed, vertex(k, t, v));
            d[v] = dot(e, e);
          }
          const std::size_t nv = nearest(d, 1)[0];
          Vec3 arm = h - at(s.posed, vertex(k, t, nv));
          const double q = dot(arm, at(s.posed_normals, vertex(k, t, nv)));
          if (std::abs(q) < best) {
            best = std::abs(q);
            best_q = q;
            best_v = nv;
            best_arm = arm;
          }
        }
        if (!std::isfinite(best)) continue;  // empty region: adds 0
        const double w = 0.1 * lambda / double(R);
        out.pull[k] += w * std::min(best, s.pull_reach);
        if (!(best < s.pull_reach)) continue;  // not pulled: no gradient
        const std::size_t i = vertex(k, t, best_v);
        add(out.grad_pull, i, at(s.posed_normals, i), -w * sgn(best_q));
        add(out.grad_pull_normals, i, best_arm, w * sgn(best_q));
      }
    }
  }
  return out;
}

}  // namespace copvk::reference
