// SPDX-License-Identifier: BSD-2-Clause
// The SQP in float with the float defaults of settings.hpp: Hock-Schittkowski
// problem 71 (equality, inequality and bounds; derivatives by float jets),
// against its published optimum, with the KKT residuals recomputed in
// double at the returned point.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>

#include "sailopt/core/jet.hpp"
#include "sailopt/core/sqp.hpp"

namespace {

// HS 71: min x1 x4 (x1 + x2 + x3) + x3  s.t.  x1^2 + x2^2 + x3^2 + x4^2 = 40,
// x1 x2 x3 x4 >= 25, 1 <= x <= 5; from (1, 5, 5, 1). Published optimum
// (Hock & Schittkowski 1981): f* = 17.0140173 at (1, 4.7429994, 3.8211503,
// 1.3794082).
template <class S>
struct Hs071 {
  using Scalar = S;
  using EvalStatus = sailopt::EvalOk;
  static constexpr int kVars = 4, kEq = 1, kIneq = 1;
  using Vector = Eigen::Matrix<S, 4, 1>;
  using ConVector = Eigen::Matrix<S, 2, 1>;

  template <class T>
  static void functions(const std::array<T, 4>& x, T& f, std::array<T, 2>& c) {
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    c[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40;
    c[1] = x[0] * x[1] * x[2] * x[3];
  }
  template <bool kSecond>
  static void jets(const Vector& x, sailopt::Jet<4, kSecond, 4, S>& f, std::array<sailopt::Jet<4, kSecond, 4, S>, 2>& c) {
    using J = sailopt::Jet<4, kSecond, 4, S>;
    const std::array<J, 4> xj{J::variable(x[0], 0), J::variable(x[1], 1), J::variable(x[2], 2), J::variable(x[3], 3)};
    functions(xj, f, c);
  }
  void bounds(Vector& xl, Vector& xu) const {
    xl.setConstant(1);
    xu.setConstant(5);
  }
  void inequality_bounds(Eigen::Matrix<S, 1, 1>& cl, Eigen::Matrix<S, 1, 1>& cu) const {
    cl[0] = 25;
    cu[0] = std::numeric_limits<S>::infinity();
  }
  bool evaluate(const Vector& x, S& f, ConVector& c) const {
    std::array<S, 2> ca;
    functions(std::array<S, 4>{x[0], x[1], x[2], x[3]}, f, ca);
    c << ca[0], ca[1];
    return true;
  }
  bool gradients(const Vector& x, Vector& g, Eigen::Matrix<S, 2, 4>& jac) const {
    sailopt::Jet<4, false, 4, S> f;
    std::array<sailopt::Jet<4, false, 4, S>, 2> c;
    jets<false>(x, f, c);
    g = f.g;
    jac.row(0) = c[0].g.transpose();
    jac.row(1) = c[1].g.transpose();
    return true;
  }
  bool lagrangian_hessian(const Vector& x, S sigma, const ConVector& y, Eigen::Matrix<S, 4, 4>& h) const {
    sailopt::Jet<4, true, 4, S> f;
    std::array<sailopt::Jet<4, true, 4, S>, 2> c;
    jets<true>(x, f, c);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) h(a, b) = sigma * f.h(a, b) + y[0] * c[0].h(a, b) + y[1] * c[1].h(a, b);
    return true;
  }
  EvalStatus last_eval_status() const { return EvalStatus::kOk; }
};

}  // namespace

TEST_CASE("sqp float: HS 71 in float reaches the published optimum, KKT checked in double", "[sqp][float]") {
  using Nlp = Hs071<float>;
  Nlp nlp;
  static sailopt::Sqp<Nlp, sailopt::DenseSubproblem<Nlp>> sqp;
  const auto& r = sqp.solve(nlp, Nlp::Vector(1, 5, 5, 1));
  INFO("status " << sailopt::to_string(r.status) << ", " << r.iterations << " iterations");
  REQUIRE(r.solved());
  // float's objective is rounded to ~eps_f |terms| (terms ~ 40): 1e-5 relative.
  CHECK(r.objective == Approx(17.0140173).epsilon(1e-5));
  // The residuals in double at the float point and multipliers (the
  // independent check): within the float tolerances the SQP claims, plus
  // the rounding of the float evaluation it judged them by (~eps_f times the
  // terms, O(100) here).
  const sailopt::BasicSqpSettings<float> tol{};
  Hs071<double> exact;
  const Eigen::Vector4d x = r.x.cast<double>();
  const Eigen::Vector2d y = r.y.cast<double>();
  Eigen::Vector4d g;
  Eigen::Matrix<double, 2, 4> jac;
  Eigen::Vector2d c;
  double f = 0;
  REQUIRE(exact.gradients(x, g, jac));
  REQUIRE(exact.evaluate(x, f, c));
  const double rounding = 100 * std::numeric_limits<float>::epsilon() * 100;
  const double stationarity = (g + jac.transpose() * y + r.y_bound.cast<double>()).lpNorm<Eigen::Infinity>();
  CHECK(stationarity <= tol.stationarity_tol + rounding);
  CHECK(std::abs(c[0]) <= tol.feasibility_tol + rounding);
  CHECK(c[1] >= 25 - (tol.feasibility_tol + rounding));
  CHECK((x.array() >= 1.0 - tol.feasibility_tol).all());
  CHECK((x.array() <= 5.0 + tol.feasibility_tol).all());
  CHECK(std::abs(y[1] * (c[1] - 25)) <= tol.complementarity_tol + rounding);
}
