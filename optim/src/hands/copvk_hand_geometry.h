#pragma once
// The construction of copvk's own hand (docs/design.md, "copvk's own hand"): the right hand's
// rest mesh, skin weights, joints and contact regions, straight as built. copvk_hand.cpp adds the
// joint limits, bends the thumb into its rest shape and mirrors the left hand.
#include <Eigen/Core>
#include <array>

#include "copvk/optim/hands/copvk_hand.h"

namespace copvk {

CopvkHandModel copvk_right_hand_geometry();

// A joint frame as CopvkHandModel stores it.
std::array<double, 9> row_major(const Eigen::Matrix3d& m);

}  // namespace copvk
