#include "reference/soft_silhouette_reference.h"

#include <algorithm>
#include <cmath>

namespace copvk::reference {
namespace {

struct Projected {
  double u, v, z;
};

struct PairGeometry {
  double d;       // signed squared distance, px^2
  int edge;       // nearest edge: 0 AB, 1 BC, 2 CA
  double t;       // parameter of the nearest point on that edge
  double dx, dy;  // pixel minus nearest point
  int tie_edge;   // another edge as near (within 1e-6 px^2) whose nearest point is elsewhere, or -1
};

PairGeometry geometry(double px, double py, const Projected* q[3]) {
  PairGeometry best{INFINITY, 0, 0, 0, 0, -1};
  double nx[3], ny[3], dist[3];
  for (int e = 0; e < 3; ++e) {
    const Projected& a = *q[e];
    const Projected& b = *q[(e + 1) % 3];
    double ex = b.u - a.u, ey = b.v - a.v;
    double len2 = ex * ex + ey * ey;
    double t = len2 > 0 ? std::clamp(((px - a.u) * ex + (py - a.v) * ey) / len2, 0.0, 1.0) : 0.0;
    double dx = px - (a.u + t * ex), dy = py - (a.v + t * ey);
    double d2 = dx * dx + dy * dy;
    nx[e] = px - dx;
    ny[e] = py - dy;
    dist[e] = d2;
    if (d2 < best.d) best = {d2, e, t, dx, dy, -1};
  }
  for (int e = 0; e < 3; ++e) {
    const bool other_point =
        std::abs(nx[e] - nx[best.edge]) + std::abs(ny[e] - ny[best.edge]) > 1e-3;
    if (e != best.edge && other_point && dist[e] - best.d < 1e-6) best.tie_edge = e;
  }
  auto cross = [&](const Projected& a, const Projected& b) {
    return (b.u - a.u) * (py - a.v) - (b.v - a.v) * (px - a.u);
  };
  double area2 =
      (q[1]->u - q[0]->u) * (q[2]->v - q[0]->v) - (q[1]->v - q[0]->v) * (q[2]->u - q[0]->u);
  double orient = area2 > 0 ? 1 : (area2 < 0 ? -1 : 0);
  bool inside = orient != 0 && orient * cross(*q[0], *q[1]) >= 0 &&
                orient * cross(*q[1], *q[2]) >= 0 && orient * cross(*q[2], *q[0]) >= 0;
  if (inside) best.d = -best.d;
  return best;
}

double cutoff(double sigma) { return sigma * std::log((1 - 1e-4) / 1e-4); }

std::vector<Projected> project(const Scene& s) {
  std::vector<Projected> out(s.vertices_camera.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double x = s.vertices_camera[3 * i], y = s.vertices_camera[3 * i + 1],
           z = s.vertices_camera[3 * i + 2];
    out[i] = {s.K.fx * x / z + s.K.cx, s.K.fy * y / z + s.K.cy, z};
  }
  return out;
}

bool face_valid(const Scene& s, const std::vector<Projected>& p, std::size_t f) {
  for (int c = 0; c < 3; ++c)
    if (p[s.faces[3 * f + c]].z < s.near_z) return false;
  return true;
}

void mix(std::uint64_t& h, std::uint64_t v) { h = (h ^ v) * 0x100000001b3ull; }

// Forward; when `grad_s` is given, also accumulates dL/dV_camera from dL/dS per pixel.
Evaluation evaluate(const Scene& s, const std::vector<double>* grad_s) {
  const auto p = project(s);
  const double d_max = cutoff(s.sigma);
  const std::size_t nf = s.faces.size() / 3;
  Evaluation out;
  out.silhouette.assign(std::size_t(s.width) * s.height, 0.0);
  out.pattern = 0xcbf29ce484222325ull;
  std::vector<double> grad2(p.size() * 2, 0.0);
  out.kink_vertices.assign(p.size(), 0);
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      // Calls visit(face, geometry) for every face that counts at this pixel.
      auto for_each_face = [&](auto&& visit) {
        for (std::size_t f = 0; f < nf; ++f) {
          if (!face_valid(s, p, f)) continue;
          const Projected* q[3] = {&p[s.faces[3 * f]], &p[s.faces[3 * f + 1]],
                                   &p[s.faces[3 * f + 2]]};
          PairGeometry g = geometry(px, py, q);
          if (g.d < d_max) visit(f, g);
        }
      };
      double prod = 1;
      for_each_face([&](std::size_t, const PairGeometry& g) {
        prod *= 1.0 / (1.0 + std::exp(-g.d / s.sigma));
      });
      const std::size_t pixel = std::size_t(y) * s.width + x;
      out.silhouette[pixel] = 1 - prod;
      if (!grad_s || (*grad_s)[pixel] == 0) continue;
      const double coef = -(*grad_s)[pixel] / s.sigma * prod;
      for_each_face([&](std::size_t f, const PairGeometry& g) {
        mix(out.pattern, (pixel * nf + f) * 4 + g.edge);
        if (g.tie_edge >= 0)
          for (int e : {g.edge, g.tie_edge})
            for (int c : {e, (e + 1) % 3}) out.kink_vertices[s.faces[3 * f + c]] = 1;
        const double dl_dd = coef / (1.0 + std::exp(g.d / s.sigma));
        const double w = (g.d < 0 ? 2.0 : -2.0) * dl_dd;
        const std::uint32_t v0 = s.faces[3 * f + g.edge], v1 = s.faces[3 * f + (g.edge + 1) % 3];
        grad2[2 * v0] += w * g.dx * (1 - g.t);
        grad2[2 * v0 + 1] += w * g.dy * (1 - g.t);
        grad2[2 * v1] += w * g.dx * g.t;
        grad2[2 * v1 + 1] += w * g.dy * g.t;
      });
    }
  }
  if (grad_s) {
    out.grad_camera.assign(p.size() * 3, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double gu = grad2[2 * i], gv = grad2[2 * i + 1];
      if (gu == 0 && gv == 0) continue;
      out.grad_camera[3 * i] = gu * s.K.fx / p[i].z;
      out.grad_camera[3 * i + 1] = gv * s.K.fy / p[i].z;
      out.grad_camera[3 * i + 2] = -(gu * (p[i].u - s.K.cx) + gv * (p[i].v - s.K.cy)) / p[i].z;
    }
  }
  return out;
}

}  // namespace

std::vector<double> pose_vertices(const std::vector<float>& vo, const View& view) {
  std::vector<double> out(vo.size());
  const auto& T = view.T_camera_from_object;
  for (std::size_t i = 0; i < vo.size() / 3; ++i) {
    const double x = view.scale * double(vo[3 * i]), y = view.scale * double(vo[3 * i + 1]),
                 z = view.scale * double(vo[3 * i + 2]);
    for (int r = 0; r < 3; ++r)
      out[3 * i + r] = double(T[4 * r]) * x + double(T[4 * r + 1]) * y + double(T[4 * r + 2]) * z +
                       double(T[4 * r + 3]);
  }
  return out;
}

Evaluation silhouette(const Scene& scene) { return evaluate(scene, nullptr); }

Evaluation mask_loss(const Scene& scene, const std::vector<std::uint8_t>& labels,
                     MaskLossKind kind) {
  Evaluation fwd = evaluate(scene, nullptr);
  double squares = 0, ref_sum = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double keep = labels[i] == 2 ? 0 : 1, ref = labels[i] == 1 ? 1 : 0;
    const double r = keep * fwd.silhouette[i] - ref;
    squares += r * r;
    ref_sum += ref;
  }
  double scale = 2;
  double loss = squares;
  if (kind == MaskLossKind::Normalized) {
    const double normalized = squares / (ref_sum + 1e-7);
    loss = std::min(100.0, normalized);
    scale = normalized < 100 ? 2 / (ref_sum + 1e-7) : 0;
  }
  std::vector<double> grad(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double keep = labels[i] == 2 ? 0 : 1, ref = labels[i] == 1 ? 1 : 0;
    grad[i] = scale * keep * (keep * fwd.silhouette[i] - ref);
  }
  Evaluation out = evaluate(scene, &grad);
  out.loss = loss;
  return out;
}

Evaluation backward(const Scene& scene, const std::vector<double>& grad_silhouette) {
  return evaluate(scene, &grad_silhouette);
}

}  // namespace copvk::reference
