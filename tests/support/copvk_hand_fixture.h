#pragma once
// copvk's own hand as the hand tests share it: both models, named meshes, random poses and
// small accessors.
#include <Eigen/Core>
#include <cstddef>
#include <random>
#include <span>
#include <vector>

#include "copvk/optim/hands/copvk_hand.h"

namespace copvk::test {

const CopvkHandModel& right_hand();
const CopvkHandModel& left_hand();
HandMesh rest_mesh(const CopvkHandModel& model);
// Uniform within `fraction` of each limit (the range scaled about the rest pose).
std::vector<double> random_pose(const CopvkHandModel& model, std::mt19937& rng, double fraction);

Eigen::Vector3d point(std::span<const double> xyz, std::size_t i);
Eigen::Vector3d normal(const HandMesh& mesh, std::size_t i);
double signed_volume(std::span<const double> xyz, std::span<const std::uint32_t> faces);

}  // namespace copvk::test
