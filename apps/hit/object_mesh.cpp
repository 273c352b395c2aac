#include "hit/object_mesh.h"

namespace copvk::hit {

io::TriangleMesh object_mesh_metres(const Bundle& b) {
  io::TriangleMesh mesh = io::load_mesh(b.object.mesh);
  for (float& v : mesh.vertices) v = float(v * b.object.metres_per_unit);
  return mesh;
}

}  // namespace copvk::hit
