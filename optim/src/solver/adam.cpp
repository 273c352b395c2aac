#include "copvk/optim/solver/adam.h"

#include <cmath>

#include "copvk/engine/error.h"

namespace copvk {

Adam::Adam(std::size_t parameters, const AdamSettings& settings)
    : settings_(settings),
      m_(Eigen::VectorXd::Zero(Eigen::Index(parameters))),
      v_(Eigen::VectorXd::Zero(Eigen::Index(parameters))) {}

std::size_t Adam::step(Eigen::Ref<Eigen::VectorXd> x, const Eigen::VectorXd& g) {
  if (x.size() != m_.size() || g.size() != m_.size())
    fail_input("Adam: " + std::to_string(x.size()) + " parameters and " + std::to_string(g.size()) +
               " gradients; expected " + std::to_string(m_.size()));
  ++steps_;
  const double b1 = settings_.beta1, b2 = settings_.beta2;
  const double correction1 = 1 - std::pow(b1, double(steps_));
  const double correction2 = 1 - std::pow(b2, double(steps_));
  std::size_t zeroed = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double gi = g[i];
    if (!std::isfinite(gi)) {
      gi = 0;
      ++zeroed;
    }
    m_[i] = b1 * m_[i] + (1 - b1) * gi;
    v_[i] = b2 * v_[i] + (1 - b2) * gi * gi;
    x[i] -= settings_.learning_rate * (m_[i] / correction1) /
            (std::sqrt(v_[i] / correction2) + settings_.epsilon);
  }
  return zeroed;
}

}  // namespace copvk
