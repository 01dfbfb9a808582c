// SPDX-License-Identifier: BSD-2-Clause
// The model of paper section II against values computed by hand, and RK4's
// order of accuracy.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "sailopt/models/sailboat/model.hpp"

using namespace sailopt;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
constexpr double kPi = std::numbers::pi;
// Exact arithmetic on a few roundings of double: 1e-14 relative.
constexpr double kRel = 1e-14;
}  // namespace

TEST_CASE("model: lift coefficient (13) and (14) at hand-computed points") {
  // (13): 2 pi * 0.1 * 10/12 = pi/6 = 0.5235987755982988
  CHECK_THAT(lift_coefficient_linear(0.1), WithinRel(kPi / 6, kRel));
  // (14) at 0: the two stall terms cancel, exp(-12) - exp(-12).
  CHECK(lift_coefficient(0.0, kPaperParams) == 0.0);
  // (14) at phi_t = 12 deg = pi/15: (13) gives 2 pi (pi/15) 10/12 = pi^2/9,
  // the first stall term exp(0) = 1, the second exp(-24 deg... ) = exp(-24).
  CHECK_THAT(lift_coefficient(kPi / 15, kPaperParams),
             WithinRel(kPi * kPi / 9 - 1 + std::exp(-24.0), kRel));
  // (14) at 0.1 rad: pi/6 - exp((0.1 - pi/15) 180/pi) + exp((-0.1 - pi/15) 180/pi)
  //   = 0.52359877560 - exp(-6.27042205) + exp(-17.72957795) = 0.521707365418338
  CHECK_THAT(lift_coefficient(0.1, kPaperParams), WithinRel(0.521707365418338, 1e-13));
  // Odd symmetry of (14).
  CHECK_THAT(lift_coefficient(-0.1, kPaperParams), WithinRel(-0.521707365418338, 1e-13));
}

TEST_CASE("model: drag coefficient (20)") {
  CHECK(drag_coefficient(0.0) == 0.01);
  // 0.01 + 1/(10 pi) = 0.041830988618379
  CHECK_THAT(drag_coefficient(1.0), WithinRel(0.01 + 1 / (10 * kPi), kRel));
  CHECK_THAT(drag_coefficient(-1.0), WithinRel(0.041830988618379, 1e-13));
}

TEST_CASE("model: the four forces at a hand-computed state") {
  // v = (3, 4), |v| = 5; w = (-5, 0) so s = w - v = (-8, -4), |s|^2 = 80.
  const State<double> x{0.1, 7.0, -2.0, 3.0, 4.0};  // gamma = 0.1 rad; position is irrelevant
  const Control<double> u{0.0, 0.1};               // alpha = 0.1 rad
  Forces<double> f;
  REQUIRE(forces(x, u, kPaperParams, f) == ModelStatus::kOk);
  const double cl = 0.521707365418338, cd = 0.01866371312718515;  // (14), (20) at 0.1 rad
  // Sail: 1/2 rho_a |s|^2 A_a = 0.5 * 1.2 * 80 * 16 = 768 N per unit coefficient.
  // (11): e = [0 1; -1 0] s/|s| = (-4, 8)/sqrt(80); (18) with E1: e = (-8, -4)/sqrt(80).
  const double r80 = std::sqrt(80.0);
  CHECK_THAT(f.sail_lift.x, WithinRel(768 * cl * -4 / r80, kRel * 10));
  CHECK_THAT(f.sail_lift.y, WithinRel(768 * cl * 8 / r80, kRel * 10));
  CHECK_THAT(f.sail_drag.x, WithinRel(768 * cd * -8 / r80, kRel * 10));
  CHECK_THAT(f.sail_drag.y, WithinRel(768 * cd * -4 / r80, kRel * 10));
  // Water: 1/2 rho_w |v|^2 A_w = 0.5 * 1000 * 25 * 1.21 = 15125 N per unit coefficient.
  // (12): e = [0 -1; 1 0] v/|v| = (-0.8, 0.6); (19): e = -v/|v| = (-0.6, -0.8).
  CHECK_THAT(f.water_lift.x, WithinRel(15125 * cl * -0.8, kRel * 10));
  CHECK_THAT(f.water_lift.y, WithinRel(15125 * cl * 0.6, kRel * 10));
  CHECK_THAT(f.water_drag.x, WithinRel(15125 * cd * -0.6, kRel * 10));
  CHECK_THAT(f.water_drag.y, WithinRel(15125 * cd * -0.8, kRel * 10));

  // (4)-(7): p' = v, gamma' = omega, v' = sum of forces / 240 kg.
  State<double> xdot;
  REQUIRE(dynamics(x, Control<double>{0.01, 0.1}, kPaperParams, xdot) == ModelStatus::kOk);
  CHECK(xdot[kGamma] == 0.01);
  CHECK(xdot[kPx] == 3.0);
  CHECK(xdot[kPy] == 4.0);
  const double fx = f.sail_lift.x + f.sail_drag.x + f.water_lift.x + f.water_drag.x;
  CHECK_THAT(xdot[kVx], WithinRel(fx / 240.0, kRel * 10));
}

TEST_CASE("model: singular points are reported, never NaN") {
  State<double> out;
  const Control<double> u{0.0, 0.1};
  // |v| = 0: the water force directions (12), (19) are undefined.
  CHECK(dynamics(State<double>{0, 0, 0, 0, 0}, u, kPaperParams, out) == ModelStatus::kZeroBoatSpeed);
  // v = w: no apparent wind, (11), (18) undefined.
  CHECK(dynamics(State<double>{0, 0, 0, -5, 0}, u, kPaperParams, out) == ModelStatus::kZeroApparentWind);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(dynamics(State<double>{nan, 0, 0, 1, 1}, u, kPaperParams, out) == ModelStatus::kNonFinite);
  CHECK(dynamics(State<double>{0, 0, 0, 1, 1}, Control<double>{nan, 0}, kPaperParams, out) ==
        ModelStatus::kNonFinite);
  CHECK(rk4_step(State<double>{0, 0, 0, 0, 0}, u, 0.1, kPaperParams, out) == ModelStatus::kZeroBoatSpeed);
}

TEST_CASE("model: runs in float, close to double") {
  const State<double> xd{-0.01, 0, 0, 4.0, 3.0};
  const State<float> xf{-0.01f, 0, 0, 4.0f, 3.0f};
  State<double> nd;
  State<float> nf;
  REQUIRE(rk4_step(xd, Control<double>{0.01, 0.15}, 0.3, kPaperParams, nd) == ModelStatus::kOk);
  REQUIRE(rk4_step(xf, Control<float>{0.01f, 0.15f}, 0.3, kPaperParams, nf) == ModelStatus::kOk);
  // float has 24 bits (6e-8); a few dozen operations: 1e-5 relative.
  for (int i = 0; i < kStateDim; ++i) CHECK_THAT(double(nf[i]), WithinAbs(nd[i], 1e-5 * (1 + std::abs(nd[i]))));
}

TEST_CASE("model: RK4 error shrinks 16x per halving of dt") {
  // Integrate 1.2 s of a turning, accelerating boat; the reference uses 1/4096 of the step.
  const State<double> x0{-0.05, 0, 0, 2.0, 2.5};
  const Control<double> u{0.03, 0.15};
  const double horizon = 1.2;
  const auto integrate = [&](int steps) {
    State<double> x = x0, next;
    for (int k = 0; k < steps; ++k) {
      REQUIRE(rk4_step(x, u, horizon / steps, kPaperParams, next) == ModelStatus::kOk);
      x = next;
    }
    return x;
  };
  const State<double> reference = integrate(4 * 4096);
  double previous = 0.0;
  for (int steps : {4, 8, 16, 32}) {
    const State<double> x = integrate(steps);
    double err = 0.0;
    for (int i = 0; i < kStateDim; ++i) err = std::max(err, std::abs(x[i] - reference[i]));
    if (previous > 0.0) {
      INFO("steps " << steps << " error " << err << " ratio " << previous / err);
      // Fourth order: the ratio tends to 2^4 = 16; 12..20 allows for the
      // higher-order terms still visible at the coarse steps.
      CHECK(previous / err > 12.0);
      CHECK(previous / err < 20.0);
    }
    previous = err;
  }
}
