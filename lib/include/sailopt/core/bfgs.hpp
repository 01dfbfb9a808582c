// SPDX-License-Identifier: BSD-2-Clause
// Powell's damped BFGS update, which keeps the approximation positive
// definite whatever the curvature of the Lagrangian along the step.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <type_traits>

namespace sailopt {

template <int kDim, class Scalar>
void damped_bfgs_update(Eigen::Matrix<Scalar, kDim, kDim>& b, const Eigen::Matrix<std::type_identity_t<Scalar>, kDim, 1>& s,
                        const Eigen::Matrix<std::type_identity_t<Scalar>, kDim, 1>& y) {
  const Eigen::Matrix<Scalar, kDim, 1> bs = b * s;
  const Scalar sbs = s.dot(bs);
  // No step in this block (s'Bs below the smallest normal): nothing to learn.
  if (!(sbs > std::numeric_limits<Scalar>::min())) return;
  const Scalar sy = s.dot(y);
  // Powell: mix y with Bs so that s'r >= 0.2 s'Bs.
  const Scalar theta = sy >= Scalar(0.2) * sbs ? Scalar(1) : Scalar(0.8) * sbs / (sbs - sy);
  const Eigen::Matrix<Scalar, kDim, 1> r = theta * y + (Scalar(1) - theta) * bs;
  b += r * r.transpose() / s.dot(r) - bs * bs.transpose() / sbs;
}

}  // namespace sailopt
