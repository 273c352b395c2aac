#pragma once
// What separates a generated bundle's inputs from its ground truth (docs/synthetic.md, "Noise"):
// hand estimates like an off-the-shelf estimator's (HaMeR), noisy mask boundaries with holes,
// camera pose noise, and optionally an instance mesh that differs from the category template.
#include <cstdint>
#include <string>
#include <vector>

#include "io/triangle_mesh.h"
#include "synth/poses.h"
#include "synth/random.h"

namespace copvk::synth {

enum class NoiseLevel { None, Low, Default, High };

struct NoiseSettings {
  double wrist_m = 0, wrist_deg = 0;  // per-frame wrist error (standard deviation per axis)
  double finger_rad = 0;              // per joint-angle component
  double miss_rate = 0;               // frames where the estimator finds no hand
  double mask_px = 0;                 // amplitude of mask boundary displacement
  double holes_per_frame = 0;         // mean number of small holes per mask
  double camera_m = 0, camera_deg = 0;
  double instance_scale = 0;  // instance vs template: anisotropic scale, std. dev.
  double instance_bulge = 0;  // and a smooth radial bulge
};

NoiseLevel parse_noise_level(const std::string& name);  // throws copvk::Error naming the value
const char* noise_level_name(NoiseLevel level);
NoiseSettings noise_settings(NoiseLevel level);

// Temporally correlated noise (AR(1), correlation `rho` per frame) with a given stationary
// standard deviation per component.
class CorrelatedNoise {
 public:
  CorrelatedNoise(std::size_t components, double sigma, double rho = 0.7)
      : state_(components, 0.0), sigma_(sigma), rho_(rho) {}
  const std::vector<double>& next(Random& random);

 private:
  std::vector<double> state_;
  double sigma_, rho_;
  bool started_ = false;
};

// `pose` moved by a translation of `t` (metres) and a rotation vector of `r` (radians), applied
// in the pose's own frame.
Pose perturbed(const Pose& pose, const double* t, const double* r);

// Displaces the boundary of a 0/1 mask by up to `amplitude_px` along a smooth random field and
// punches small holes. Deterministic for a given random state.
void perturb_mask(std::vector<std::uint8_t>& mask, int width, int height, double amplitude_px,
                  double holes_per_frame, Random& random);

// The object as it "really" is when the solver only knows a category template: scaled
// anisotropically and bulged, still resting on its base (z = min z kept).
io::TriangleMesh instance_of(const io::TriangleMesh& templ, const NoiseSettings& noise,
                             Random& random);

}  // namespace copvk::synth
