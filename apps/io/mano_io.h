#pragma once
// A MANO model converted from the official MANO_RIGHT.pkl / MANO_LEFT.pkl by
// scripts/mano_to_npz.py: an .npz with v_template (V, 3), shapedirs (V, 3, 10), posedirs
// (V, 3, 135), J_regressor (16, V), weights (V, 16), kintree_table (2, 16), f (F, 3),
// hands_components (45, 45) and hands_mean (45,).
#include <filesystem>

#include "copvk/optim/hands/mano_hand.h"

namespace copvk::io {

ManoModel load_mano_npz(const std::filesystem::path& path);

}  // namespace copvk::io
