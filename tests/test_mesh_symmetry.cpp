// Symmetry about the vertical axis: surfaces of revolution, a box's half turn, a mug's handle,
// and the axis found off the origin.
#include <catch2/catch.hpp>

#include "copvk/optim/geometry/mesh_symmetry.h"
#include "synth/objects.h"

using namespace copvk;

namespace {

std::vector<double> as_double(const io::TriangleMesh& m, const Eigen::Vector3d& shift = {0, 0, 0}) {
  std::vector<double> out;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) out.push_back(m.vertices[i] + shift[i % 3]);
  return out;
}

// A closed box a x b x c standing on z = 0, centred on (x0, y0).
void box(double a, double b, double c, double x0, double y0, std::vector<double>& v,
         std::vector<std::uint32_t>& f) {
  for (int i = 0; i < 8; ++i)
    v.insert(v.end(), {x0 + ((i & 1) ? a : -a) / 2, y0 + ((i & 2) ? b : -b) / 2, (i & 4) ? c : 0});
  f = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
       2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
}

}  // namespace

TEST_CASE("vertical symmetry: revolved objects, a box, a handle", "[metrics]") {
  for (const char* category : {"glass", "bowl", "plate", "bottle"}) {
    INFO(category);
    const io::TriangleMesh m = synth::generated_object(category);
    const DetectedSymmetry s = detect_vertical_symmetry(as_double(m), m.faces);
    CHECK(s.kind == VerticalSymmetry::Continuous);
  }
  const io::TriangleMesh mug = synth::generated_object("mug");
  CHECK(detect_vertical_symmetry(as_double(mug), mug.faces).kind == VerticalSymmetry::None);

  std::vector<double> v;
  std::vector<std::uint32_t> f;
  box(0.10, 0.06, 0.04, 0.3, -0.2, v, f);
  const DetectedSymmetry b = detect_vertical_symmetry(v, f);
  CHECK(b.kind == VerticalSymmetry::HalfTurn);
  CHECK(b.axis_point.isApprox(Eigen::Vector3d(0.3, -0.2, 0), 1e-12));

  // Off the origin the axis goes through the bounding box's centre.
  const io::TriangleMesh glass = synth::generated_object("glass");
  const DetectedSymmetry shifted =
      detect_vertical_symmetry(as_double(glass, {0.5, 0.25, 0}), glass.faces);
  CHECK(shifted.kind == VerticalSymmetry::Continuous);
  CHECK((shifted.axis_point - Eigen::Vector3d(0.5, 0.25, 0)).norm() < 1e-3);
}
