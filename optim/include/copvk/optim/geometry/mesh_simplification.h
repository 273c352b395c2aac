#pragma once
// A coarser stand-in for an object mesh, for the coarse stage of coarse-to-fine optimisation:
// a silhouette's cost grows with the faces drawn, and E_SG's with the vertices.
#include <cstddef>

#include "copvk/optim/solver/segment_energies.h"

namespace copvk {

struct SimplifiedMesh {
  ObjectMesh mesh;
  // The largest deviation from the original surface that the simplification allowed itself,
  // relative to the mesh's extent (meshoptimizer's measure).
  double error = 0;
};

// Edge collapses (meshoptimizer's quadric simplifier) towards face_fraction of the faces,
// stopping earlier where a collapse would move the surface by more than max_error of the
// extent. The vertices kept are original vertices, in their original order, with their
// original normals (the full mesh's surface normals there, not those of the coarser faces).
// face_fraction >= 1 returns the mesh as it is.
SimplifiedMesh simplified_mesh(const ObjectMesh& mesh, double face_fraction, double max_error);

}  // namespace copvk
