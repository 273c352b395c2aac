#include "synth/objects.h"

#include <cmath>
#include <numbers>
#include <utility>

#include "copvk/engine/error.h"

namespace copvk::synth {
namespace {

constexpr int kSegments = 32;  // around the axis

struct ProfilePoint {
  double r, z;
};

void append(io::TriangleMesh& to, const io::TriangleMesh& part) {
  const auto base = static_cast<std::uint32_t>(to.vertex_count());
  to.vertices.insert(to.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (std::uint32_t f : part.faces) to.faces.push_back(base + f);
}

// Revolves a profile about z. The first and last points lie on the axis (r = 0) and become
// poles, so the surface is closed; the profile runs bottom to top on the outside and, for
// containers, back down on the inside.
io::TriangleMesh lathe(const std::vector<ProfilePoint>& profile) {
  io::TriangleMesh m;
  const int rings = static_cast<int>(profile.size()) - 2;
  m.vertices = {0.0f, 0.0f, float(profile.front().z)};
  for (int i = 1; i <= rings; ++i)
    for (int s = 0; s < kSegments; ++s) {
      const double a = 2 * std::numbers::pi * s / kSegments;
      m.vertices.insert(m.vertices.end(), {float(profile[i].r * std::cos(a)),
                                           float(profile[i].r * std::sin(a)), float(profile[i].z)});
    }
  m.vertices.insert(m.vertices.end(), {0.0f, 0.0f, float(profile.back().z)});
  const auto ring = [](int i, int s) {
    return static_cast<std::uint32_t>(1 + (i - 1) * kSegments + (s % kSegments));
  };
  const auto top = static_cast<std::uint32_t>(1 + rings * kSegments);
  for (int s = 0; s < kSegments; ++s) {
    m.faces.insert(m.faces.end(), {0, ring(1, s + 1), ring(1, s)});
    for (int i = 1; i < rings; ++i)
      m.faces.insert(m.faces.end(), {ring(i, s), ring(i, s + 1), ring(i + 1, s + 1), ring(i, s),
                                     ring(i + 1, s + 1), ring(i + 1, s)});
    m.faces.insert(m.faces.end(), {ring(rings, s), ring(rings, s + 1), top});
  }
  return m;
}

// A container: outer wall up from the base, a rounded rim, the inner wall down to a floor.
io::TriangleMesh container(double r_bottom, double r_top, double height, double wall) {
  std::vector<ProfilePoint> p = {{0, 0}};
  for (int i = 0; i <= 6; ++i) {
    const double t = i / 6.0;
    p.push_back({r_bottom + (r_top - r_bottom) * t, height * t});
  }
  p.push_back({r_top - wall / 2, height + wall / 3});
  for (int i = 6; i >= 0; --i) {
    const double t = i / 6.0;
    const double r = r_bottom + (r_top - r_bottom) * t - wall;
    p.push_back({r, wall + (height - wall) * t});
  }
  p.push_back({0, wall});
  return lathe(p);
}

io::TriangleMesh bottle() {
  std::vector<ProfilePoint> p = {{0, 0},        {0.032, 0},     {0.034, 0.01},
                                 {0.034, 0.14}, {0.03, 0.16},   {0.016, 0.185},
                                 {0.013, 0.2},  {0.013, 0.215}, {0, 0.215}};
  return lathe(p);
}

// A closed box from its centre, half sizes and rotation about z.
io::TriangleMesh box(double cx, double cy, double cz, double hx, double hy, double hz) {
  io::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.insert(m.vertices.end(),
                      {float(cx + (i & 1 ? hx : -hx)), float(cy + (i & 2 ? hy : -hy)),
                       float(cz + (i & 4 ? hz : -hz))});
  m.faces = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
             2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return m;
}

// A mug's handle: a closed tube bent in a half ring in the x–z plane, its ends inside the wall.
io::TriangleMesh handle(double x_wall, double z_centre, double reach, double tube) {
  io::TriangleMesh m;
  constexpr int along = 14, around = 10;
  for (int i = 0; i <= along; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi * i / along;
    const double cx = x_wall + reach * std::cos(a), cz = z_centre + reach * std::sin(a);
    for (int j = 0; j < around; ++j) {
      const double b = 2 * std::numbers::pi * j / around;
      const double off = tube * std::cos(b);
      m.vertices.insert(m.vertices.end(), {float(cx + off * std::cos(a)), float(tube * std::sin(b)),
                                           float(cz + off * std::sin(a))});
    }
  }
  const auto at = [](int i, int j) { return static_cast<std::uint32_t>(i * around + j % around); };
  for (int i = 0; i < along; ++i)
    for (int j = 0; j < around; ++j)
      m.faces.insert(m.faces.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j),
                                     at(i + 1, j + 1), at(i + 1, j)});
  // Caps: fans to a centre point at each end.
  for (int end : {0, along}) {
    const auto centre = static_cast<std::uint32_t>(m.vertex_count());
    double c[3] = {0, 0, 0};
    for (int j = 0; j < around; ++j)
      for (int k = 0; k < 3; ++k) c[k] += m.vertices[3 * at(end, j) + k] / around;
    m.vertices.insert(m.vertices.end(), {float(c[0]), float(c[1]), float(c[2])});
    for (int j = 0; j < around; ++j) {
      if (end == 0)
        m.faces.insert(m.faces.end(), {centre, at(0, j + 1), at(0, j)});
      else
        m.faces.insert(m.faces.end(), {centre, at(along, j), at(along, j + 1)});
    }
  }
  return m;
}

io::TriangleMesh with(io::TriangleMesh body, const io::TriangleMesh& part) {
  append(body, part);
  return body;
}

}  // namespace

const std::vector<std::string>& generated_categories() {
  static const std::vector<std::string> names = {"bottle", "bowl", "can",   "cup",     "glass",
                                                 "mug",    "pan",  "plate", "saucepan"};
  return names;
}

io::TriangleMesh generated_object(const std::string& category) {
  if (category == "bottle") return bottle();
  if (category == "bowl") return container(0.04, 0.075, 0.07, 0.006);
  if (category == "can")
    return lathe({{0, 0}, {0.031, 0}, {0.033, 0.005}, {0.033, 0.11}, {0.031, 0.116}, {0, 0.116}});
  if (category == "cup") return container(0.032, 0.045, 0.11, 0.004);
  if (category == "glass") return container(0.03, 0.037, 0.12, 0.003);
  if (category == "mug")
    return with(container(0.04, 0.04, 0.1, 0.005), handle(0.038, 0.05, 0.03, 0.006));
  if (category == "pan")
    return with(container(0.1, 0.12, 0.045, 0.004), box(0.195, 0, 0.035, 0.085, 0.012, 0.006));
  if (category == "plate") return container(0.07, 0.11, 0.018, 0.004);
  if (category == "saucepan")
    return with(container(0.08, 0.08, 0.09, 0.004), box(0.16, 0, 0.075, 0.085, 0.012, 0.007));
  std::string known;
  for (const auto& c : generated_categories()) known += (known.empty() ? "" : ", ") + c;
  fail_input("synth: no generated object for category \"" + category + "\"; expected one of " +
             known + ", or give --object MESH");
}

}  // namespace copvk::synth
