#pragma once
// The generator's own objects: one closed mesh per EPIC-HIT category (z up, resting on z = 0,
// metres), made as surfaces of revolution with handles where the category has one. Used when no
// CAD mesh is given, so that the generator needs no downloaded data.
#include <string>
#include <vector>

#include "io/triangle_mesh.h"

namespace copvk::synth {

const std::vector<std::string>& generated_categories();
// Throws copvk::Error (InvalidInput) for a category not in generated_categories().
io::TriangleMesh generated_object(const std::string& category);

}  // namespace copvk::synth
