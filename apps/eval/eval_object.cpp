#include "eval/eval_object.h"

#include "cop/eigen_pose.h"
#include "copvk/optim/metrics/pose_metrics.h"
#include "hit/object_mesh.h"

namespace copvk::eval {

EvalObject eval_object(const hit::Bundle& bundle) {
  const double unit = bundle.object.metres_per_unit;
  const io::TriangleMesh mesh = hit::object_mesh_metres(bundle);
  EvalObject o;
  o.faces = mesh.faces;
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3d p(mesh.vertices[3 * i], mesh.vertices[3 * i + 1],
                            mesh.vertices[3 * i + 2]);
    o.points.push_back(p);
    for (int k = 0; k < 3; ++k) o.vertices.push_back(p[k]);
  }
  o.diameter_from_bundle = bundle.object.diameter.has_value();
  o.diameter_m = o.diameter_from_bundle ? *bundle.object.diameter * unit : diameter(o.points);
  std::vector<Eigen::Isometry3d> discrete;
  for (const hit::Matrix4& m : bundle.object.symmetry.discrete) {
    Eigen::Isometry3d s = cop::isometry(m);
    s.translation() *= unit;
    discrete.push_back(s);
  }
  std::vector<ContinuousSymmetry> continuous;
  for (const auto& c : bundle.object.symmetry.continuous)
    continuous.push_back({Eigen::Vector3d(c.axis[0], c.axis[1], c.axis[2]),
                          unit * Eigen::Vector3d(c.offset[0], c.offset[1], c.offset[2])});
  o.symmetries = symmetry_transforms(discrete, continuous);
  return o;
}

}  // namespace copvk::eval
