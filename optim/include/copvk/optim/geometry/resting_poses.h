#pragma once
// The ways a rigid object can come to rest on a plane, from its mesh alone, in whatever frame
// the mesh is given, and how likely each is under the quasi-static model: dropped in a uniformly
// random orientation, the object rolls downhill on its support function (the height of its
// centre of mass over the plane as a function of the down direction) until a local minimum.
// Each minimum is a face of the convex hull over which the centre of mass projects inside; its
// probability is the share of down directions that roll into it.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace copvk {

struct RestingPose {
  Eigen::Vector3d down;  // unit, mesh frame: the outward normal of the face it stands on
  double height = 0;     // of the centre of mass above the plane, mesh units
  double probability = 0;
  // How far the centre of mass must rise to tip the object out of this pose, over its height
  // (infinite for the lowest pose): HOT3D's ranch bottle upright 0.038, a cup upright 0.12.
  double stability = 0;
};

// The centre of mass of the solid the mesh bounds at uniform density (signed tetrahedra from
// the vertex mean); for a mesh that encloses next to no volume (an open sheet), the centroid of
// its surface by area. `vertices` xyz, `faces` three indices each.
Eigen::Vector3d centre_of_mass(std::span<const float> vertices,
                               std::span<const std::uint32_t> faces);

// The resting poses of the mesh, most stable first (people set objects down the steady way
// up: the EPIC can dropped at random lands on its side nine times in ten, but it is put down
// upright), probabilities summing to 1. The support
// function is sampled at `directions` near-uniform down directions (a Fibonacci sphere). Minima
// separated by a ridge less than `merge_ridge` x the largest vertex distance from the centre of
// mass above the higher of them are one pose (a cylinder's polygonal side rolls freely: its
// faces are one way of lying, not sixteen); the merged pose keeps the lower minimum's face. The
// ridge is sampled too, so merge_ridge must exceed about half the directions' spacing (1.6
// degrees at 16,384: 0.014); HOT3D's ranch bottle upright is about 0.02 deep.
std::vector<RestingPose> resting_poses(std::span<const float> vertices,
                                       std::span<const std::uint32_t> faces,
                                       std::size_t directions = 16384, double merge_ridge = 0.015);

}  // namespace copvk
