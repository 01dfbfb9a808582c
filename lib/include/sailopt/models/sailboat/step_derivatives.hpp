// Exact first and second derivatives of the RK4 step map (z, q) -> z+ by
// forward-mode automatic differentiation (jet.hpp).
//
// Inputs are ordered (z, q) = (gamma, px, py, vx, vy, omega, alpha). The
// position enters the dynamics only through (4), p' = v, so dz+/dp = [0; I; 0]
// and every second derivative involving p is zero: only the five other inputs
// are seeded, which makes each jet operation about 2x cheaper.
#pragma once

#include <Eigen/Core>

#include "sailopt/core/jet.hpp"
#include "sailopt/models/sailboat/model.hpp"

namespace sailopt {

inline constexpr int kStepInputs = kStateDim + kControlDim;  // 7

using StepInput = Eigen::Matrix<double, kStepInputs, 1>;
using StateVector = Eigen::Matrix<double, kStateDim, 1>;

struct StepDerivatives {
  StateVector next;                                        // z+ = x_RK4(dt; z, q)
  Eigen::Matrix<double, kStateDim, kStepInputs> jacobian;  // dz+/d(z, q), 5 x 7
  Eigen::Matrix<double, kStepInputs, kStepInputs> hessian; // sum_k weight_k d2 z+_k / d(z, q)2
};

namespace detail {
// Seeded inputs: gamma, vx, vy, omega, alpha (positions in (z, q) order).
inline constexpr int kSeeded[5] = {kGamma, kVx, kVy, kStateDim + kOmega, kStateDim + kAlpha};
}  // namespace detail

// z+ and its Jacobian; with kHessian also the Hessian of weights' z+.
template <bool kHessian>
[[nodiscard]] ModelStatus rk4_step_derivatives(const StepInput& zq, double dt,
                                               const ModelParams& p, const StateVector& weights,
                                               StepDerivatives& out) {
  using J = Jet<5, kHessian>;
  State<J> z;
  Control<J> q;
  for (int i = 0; i < kStateDim; ++i) z[i] = J(zq[i]);
  for (int i = 0; i < kControlDim; ++i) q[i] = J(zq[kStateDim + i]);
  z[kGamma] = J::variable(zq[kGamma], 0);
  z[kVx] = J::variable(zq[kVx], 1);
  z[kVy] = J::variable(zq[kVy], 2);
  q[kOmega] = J::variable(zq[kStateDim + kOmega], 3);
  q[kAlpha] = J::variable(zq[kStateDim + kAlpha], 4);

  State<J> next;
  if (const ModelStatus s = rk4_step(z, q, dt, p, next); s != ModelStatus::kOk) return s;

  out.jacobian.setZero();
  out.jacobian(kPx, kPx) = 1.0;
  out.jacobian(kPy, kPy) = 1.0;
  out.hessian.setZero();
  for (int k = 0; k < kStateDim; ++k) {
    out.next[k] = next[k].v;
    for (int a = 0; a < 5; ++a) out.jacobian(k, detail::kSeeded[a]) += next[k].g[a];
    if constexpr (kHessian) {
      for (int a = 0; a < 5; ++a) {
        for (int b = a; b < 5; ++b) {
          out.hessian(detail::kSeeded[a], detail::kSeeded[b]) += weights[k] * next[k].h(a, b);
        }
      }
    }
  }
  if constexpr (kHessian) {  // the lower triangle by symmetry
    for (int a = 0; a < 5; ++a) {
      for (int b = a + 1; b < 5; ++b) {
        out.hessian(detail::kSeeded[b], detail::kSeeded[a]) = out.hessian(detail::kSeeded[a], detail::kSeeded[b]);
      }
    }
  }
  return ModelStatus::kOk;
}

}  // namespace sailopt
