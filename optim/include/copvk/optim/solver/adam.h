#pragma once
// Adam (Kingma and Ba, 2015) with the paper's settings (docs/method.md, "Poses, optimiser and
// starts"): learning rate 1e-2, no schedule; a non-finite gradient entry is zeroed before the
// update, as the authors' code does.
#include <Eigen/Core>
#include <cstddef>

namespace copvk {

struct AdamSettings {
  double learning_rate = 1e-2;
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;  // PyTorch's defaults
};

class Adam {
 public:
  Adam(std::size_t parameters, const AdamSettings& settings = {});

  // One update of `x` by the gradient `g` (same size). Returns how many entries of `g` were
  // not finite (and taken as 0).
  std::size_t step(Eigen::Ref<Eigen::VectorXd> x, const Eigen::VectorXd& g);
  std::size_t steps() const { return steps_; }

 private:
  AdamSettings settings_;
  Eigen::VectorXd m_, v_;
  std::size_t steps_ = 0;
};

}  // namespace copvk
