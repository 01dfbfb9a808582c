// SPDX-License-Identifier: BSD-2-Clause
// Powell's damped BFGS update, which keeps the approximation positive
// definite whatever the curvature of the Lagrangian along the step.
#pragma once

#include <Eigen/Core>

namespace sailopt {

template <int kDim>
void damped_bfgs_update(Eigen::Matrix<double, kDim, kDim>& b, const Eigen::Matrix<double, kDim, 1>& s,
                        const Eigen::Matrix<double, kDim, 1>& y) {
  const Eigen::Matrix<double, kDim, 1> bs = b * s;
  const double sbs = s.dot(bs);
  if (!(sbs > 1e-300)) return;  // no step in this block: nothing to learn
  const double sy = s.dot(y);
  // Powell: mix y with Bs so that s'r >= 0.2 s'Bs.
  const double theta = sy >= 0.2 * sbs ? 1.0 : 0.8 * sbs / (sbs - sy);
  const Eigen::Matrix<double, kDim, 1> r = theta * y + (1.0 - theta) * bs;
  b += r * r.transpose() / s.dot(r) - bs * bs.transpose() / sbs;
}

}  // namespace sailopt
