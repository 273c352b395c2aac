#pragma once
// The object as `copvk eval` measures it: the CAD vertices and triangles in metres, its
// diameter and its symmetry transforms.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "hit/bundle.h"

namespace copvk::eval {

struct EvalObject {
  std::vector<Eigen::Vector3d> points;  // object.mesh's vertices, metres
  std::vector<double> vertices;         // the same, xyz flat
  std::vector<std::uint32_t> faces;
  double diameter_m = 0;
  bool diameter_from_bundle = false;          // object.diameter, else measured on the vertices
  std::vector<Eigen::Isometry3d> symmetries;  // metres; the identity first
};

// Loads object.mesh and object.symmetry (continuous axes in 1-degree steps).
EvalObject eval_object(const hit::Bundle& bundle);

}  // namespace copvk::eval
