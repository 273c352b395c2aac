#pragma once
// The bundle's object.mesh in metres (object.mesh_units applied).
#include "hit/bundle.h"
#include "io/triangle_mesh.h"

namespace copvk::hit {

io::TriangleMesh object_mesh_metres(const Bundle& bundle);

}  // namespace copvk::hit
