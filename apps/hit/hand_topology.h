#pragma once
// hand_topology.json: {"faces": [[i, j, k], ...], "contact_regions": [[...], ...],
// "fingertip_regions": 5}, the hand mesh's triangles and contact regions (fingertips first).
#include <filesystem>
#include <optional>

#include "copvk/optim/hands/hand_mesh.h"
#include "hit/bundle.h"
#include "hit/problems.h"

namespace copvk::hit {

// Reads and checks the file; problems go to `problems`. Indices are checked against a vertex
// count later, when the hand's vertices are known.
std::optional<HandTopology> read_hand_topology(const std::filesystem::path& file,
                                               const std::filesystem::path& shown_as,
                                               Problems& problems);

// Writes `mesh`'s faces and contact regions as hand_topology.json (atomically).
void write_hand_topology(const std::filesystem::path& file, const HandMesh& mesh);

// The largest vertex index the topology uses, or -1 for none.
long long largest_index(const HandTopology& topology);

}  // namespace copvk::hit
