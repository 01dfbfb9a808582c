// SPDX-License-Identifier: BSD-2-Clause
// The OCP layer's AD derivatives of a stage (step map, cost, path
// constraints) against central finite differences, for the sailboat with
// its seed mask, the sailboat with every input seeded, and the unicycle.
#include <catch2/catch.hpp>
#include <random>

#include "unicycle.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"
#include "sailopt/ocp/stage.hpp"

using namespace sailopt;

namespace {

// The tack with every input seeded: the same functions without the mask.
struct UnmaskedTack : PaperProblem<10, Manoeuvre::kTack> {
  static constexpr std::array<bool, 7> kSeeded = {true, true, true, true, true, true, true};
};

template <class P>
using Input = Eigen::Matrix<double, StageLayout<P>::kIn, 1>;

// Values of the weighted sum w'F + l + mu'g at v, and F and g themselves.
template <class P>
double weighted(const P& p, const Input<P>& v, const Values<double, P::kNp>& par, double dt,
                const Eigen::Matrix<double, P::kNx, 1>& w, const Eigen::Matrix<double, P::kNg, 1>& mu,
                Eigen::Matrix<double, P::kNx + P::kNg + 1, 1>& values) {
  Values<double, P::kNx> x;
  Values<double, P::kNu> u;
  for (int k = 0; k < P::kNx; ++k) x[k] = v[k];
  for (int k = 0; k < P::kNu; ++k) u[k] = v[P::kNx + k];
  StageValues<P, double> s;
  REQUIRE(evaluate_stage(p, Stage<P::kNp>{3, dt, par}, x, u, s) == P::Status::kOk);
  double sum = s.cost;
  for (int k = 0; k < P::kNx; ++k) {
    values[k] = s.next[k];
    sum += w[k] * s.next[k];
  }
  for (int j = 0; j < P::kNg; ++j) {
    values[P::kNx + j] = s.g[j];
    sum += mu[j] * s.g[j];
  }
  values[P::kNx + P::kNg] = s.cost;
  return sum;
}

// Central differences: error O(h^2 f''') + O(eps f / h). The stall terms of
// (14) have exponents scaled by 180/pi, so third derivatives reach ~1e4 times
// the Hessian near 12 deg: h = 1e-6 keeps the truncation near 1e-8 relative,
// well inside the 1e-6 requirement. Hessian: second differences of the
// weighted sum, step 1e-4 (error O(h^2 f'''') + O(eps f / h^2) ~ 1e-8).
template <class P>
void check_against_differences(const P& p, const Input<P>& v, const Values<double, P::kNp>& par, double dt,
                               std::mt19937& rng) {
  constexpr int n = StageLayout<P>::kIn, m = P::kNx + P::kNg + 1;
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, P::kNx, 1> w;
  Eigen::Matrix<double, P::kNg, 1> mu;
  for (int k = 0; k < P::kNx; ++k) w[k] = normal(rng);
  for (int j = 0; j < P::kNg; ++j) mu[j] = normal(rng);
  StageDerivatives<P> d;
  REQUIRE(stage_derivatives<true>(p, Stage<P::kNp>{3, dt, par}, v, 1.0, w, mu, d) == P::Status::kOk);
  Eigen::Matrix<double, m, n> ad_jac;
  ad_jac.template topRows<P::kNx>() = d.jacobian;
  ad_jac.template middleRows<P::kNg>(P::kNx) = d.g_jacobian;
  ad_jac.row(m - 1) = d.cost_gradient.transpose();

  Eigen::Matrix<double, m, 1> vp, vm, v0;
  weighted(p, v, par, dt, w, mu, v0);
  CHECK((v0.template head<P::kNx>() - d.next).norm() == 0.0);  // the same arithmetic on the values
  Eigen::Matrix<double, m, n> fd_jac;
  Eigen::Matrix<double, n, n> fd_hess;
  const double h = 1e-6;
  const auto ad_gradient = [&](const Input<P>& q) {
    StageDerivatives<P> dq;
    REQUIRE(stage_derivatives<false>(p, Stage<P::kNp>{3, dt, par}, q, 1.0, w, mu, dq) == P::Status::kOk);
    return Input<P>(dq.cost_gradient + dq.jacobian.transpose() * w + dq.g_jacobian.transpose() * mu);
  };
  for (int a = 0; a < n; ++a) {
    Input<P> plus = v, minus = v;
    plus[a] += h;
    minus[a] -= h;
    weighted(p, plus, par, dt, w, mu, vp);
    weighted(p, minus, par, dt, w, mu, vm);
    fd_jac.col(a) = (vp - vm) / (2 * h);
    fd_hess.col(a) = (ad_gradient(plus) - ad_gradient(minus)) / (2 * h);
  }
  CHECK((ad_jac - fd_jac).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + ad_jac.cwiseAbs().maxCoeff()));
  const Eigen::Matrix<double, n, n> hess = dense_hessian(d);
  CHECK((hess - fd_hess).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + hess.cwiseAbs().maxCoeff()));
  CHECK((hess - hess.transpose()).norm() <= 1e-12 * (1.0 + hess.norm()));
}

// A random point in the region the problems visit: |gamma|, |alpha| <= 12 deg,
// speeds 1..6 m/s in the first quadrant, turn rates within +-2 deg/s.
Input<Tack10::Problem> random_sailboat_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-0.2, 0.2), speed(1.0, 6.0), pos(-20, 20), rate(-0.035, 0.035);
  Input<Tack10::Problem> v;
  v << angle(rng), pos(rng), pos(rng), speed(rng), speed(rng) * 0.8, rate(rng), angle(rng);
  return v;
}

}  // namespace

TEST_CASE("derivatives: sailboat stage with its seed mask against central differences") {
  std::mt19937 rng(20261212);
  const Tack10::Problem p;
  for (int trial = 0; trial < 10; ++trial) {
    INFO("trial " << trial);
    check_against_differences(p, random_sailboat_point(rng), {-5.0, 0.0}, trial % 2 ? 0.3 : 0.1, rng);
  }
}

TEST_CASE("derivatives: sailboat stage with every input seeded agrees with the mask") {
  std::mt19937 rng(7);
  const Tack10::Problem masked;
  const UnmaskedTack full;
  for (int trial = 0; trial < 10; ++trial) {
    const Input<Tack10::Problem> v = random_sailboat_point(rng);
    check_against_differences(full, v, {-5.0, 0.0}, 0.3, rng);
    const Eigen::Matrix<double, 5, 1> w = Eigen::Matrix<double, 5, 1>::Random();
    StageDerivatives<Tack10::Problem> a;
    StageDerivatives<UnmaskedTack> b;
    const Values<double, 2> wind{-5.0, 0.0};
    const Stage<2> stage{0, 0.3, wind};
    REQUIRE(stage_derivatives<true>(masked, stage, v, 1.0, w, {}, a) == ModelStatus::kOk);
    REQUIRE(stage_derivatives<true>(full, stage, v, 1.0, w, {}, b) == ModelStatus::kOk);
    // Same chain rule on the same operations, in another order of the seeds:
    // equal to rounding (1e-12 relative); the masked Hessian rows of the
    // positions are zero, and so are the full ones (4).
    CHECK((a.jacobian - b.jacobian).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + b.jacobian.cwiseAbs().maxCoeff()));
    const Eigen::Matrix<double, 7, 7> ha = dense_hessian(a), hb = dense_hessian(b);
    CHECK((ha - hb).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + hb.cwiseAbs().maxCoeff()));
    CHECK(hb.row(kPx).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + hb.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("derivatives: unicycle stage with cost and path constraint, against central differences") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(-3, 3), angle(-3, 3), speed(0, 1.5), ctl(-1, 1);
  const unicycle::Problem p;
  for (int trial = 0; trial < 10; ++trial) {
    Input<unicycle::Problem> v;
    v << pos(rng), pos(rng), angle(rng), speed(rng), ctl(rng), ctl(rng);
    INFO("trial " << trial);
    check_against_differences(p, v, {}, 0.25, rng);
  }
}

TEST_CASE("derivatives: singular points are reported") {
  Input<Tack10::Problem> v;
  v << 0, 0, 0, 0, 0, 0, 0.1;  // |v| = 0
  StageDerivatives<Tack10::Problem> d;
  const Values<double, 2> wind{-5.0, 0.0};
  CHECK(stage_derivatives<true>(Tack10::Problem{}, Stage<2>{0, 0.1, wind}, v, 1.0,
                                Eigen::Matrix<double, 5, 1>::Ones(), {}, d) == ModelStatus::kZeroBoatSpeed);
}
