// The AD derivatives of the RK4 step map against central finite differences.
#include <catch2/catch.hpp>
#include <random>

#include "sailopt/models/sailboat/step_derivatives.hpp"

using namespace sailopt;

namespace {

StateVector step(const StepInput& zq, double dt) {
  State<double> z, next;
  Control<double> q;
  for (int i = 0; i < kStateDim; ++i) z[i] = zq[i];
  for (int i = 0; i < kControlDim; ++i) q[i] = zq[kStateDim + i];
  REQUIRE(rk4_step(z, q, dt, kPaperParams, next) == ModelStatus::kOk);
  return Eigen::Map<const StateVector>(next.data());
}

// A random point in the region the problems visit: |gamma|, |alpha| <= 12 deg,
// speeds 1..6 m/s in the first quadrant, turn rates within +-2 deg/s.
StepInput random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.2, 0.2), speed(1.0, 6.0), pos(-20, 20), rate(-0.035, 0.035);
  StepInput zq;
  zq << angle(rng), pos(rng), pos(rng), speed(rng), speed(rng) * 0.8, rate(rng), angle(rng);
  return zq;
}

}  // namespace

TEST_CASE("derivatives: AD Jacobian and Hessian match central differences") {
  std::mt19937 rng(20261212);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const StepInput zq = random_point(rng);
    const double dt = trial % 2 ? 0.3 : 0.1;
    StateVector weights;
    for (int k = 0; k < kStateDim; ++k) weights[k] = normal(rng);
    StepDerivatives d;
    REQUIRE(rk4_step_derivatives<true>(zq, dt, kPaperParams, weights, d) == ModelStatus::kOk);
    CHECK((d.next - step(zq, dt)).norm() == 0.0);  // same arithmetic on the values
    StepDerivatives first;
    REQUIRE(rk4_step_derivatives<false>(zq, dt, kPaperParams, weights, first) == ModelStatus::kOk);
    CHECK((first.jacobian - d.jacobian).norm() == 0.0);

    // Central differences: error O(h^2 f''') + O(eps f / h). The stall terms
    // of (14) have exponents scaled by 180/pi, so third derivatives reach
    // ~1e4 times the Hessian near 12 deg: h = 1e-6 keeps the truncation
    // near 1e-8 relative, well inside the 1e-6 requirement (measured: the
    // error falls 100x per 10x smaller h, so it is truncation, not AD error).
    const double h = 1e-6;
    Eigen::Matrix<double, kStateDim, kStepInputs> fd_jac;
    Eigen::Matrix<double, kStepInputs, kStepInputs> fd_hess;
    for (int j = 0; j < kStepInputs; ++j) {
      StepInput plus = zq, minus = zq;
      plus[j] += h;
      minus[j] -= h;
      fd_jac.col(j) = (step(plus, dt) - step(minus, dt)) / (2 * h);
      // Hessian column j: central difference of the AD gradient of weights'z+.
      StepDerivatives dp, dm;
      REQUIRE(rk4_step_derivatives<false>(plus, dt, kPaperParams, weights, dp) == ModelStatus::kOk);
      REQUIRE(rk4_step_derivatives<false>(minus, dt, kPaperParams, weights, dm) == ModelStatus::kOk);
      fd_hess.col(j) = (dp.jacobian - dm.jacobian).transpose() * weights / (2 * h);
    }
    INFO("trial " << trial);
    CHECK((d.jacobian - fd_jac).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + d.jacobian.cwiseAbs().maxCoeff()));
    CHECK((d.hessian - fd_hess).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + d.hessian.cwiseAbs().maxCoeff()));
    CHECK((d.hessian - d.hessian.transpose()).norm() <= 1e-12 * (1.0 + d.hessian.norm()));
  }
}

TEST_CASE("derivatives: singular points are reported") {
  StepInput zq;
  zq << 0, 0, 0, 0, 0, 0, 0.1;  // |v| = 0
  StepDerivatives d;
  CHECK(rk4_step_derivatives<true>(zq, 0.1, kPaperParams, StateVector::Ones(), d) ==
        ModelStatus::kZeroBoatSpeed);
}
