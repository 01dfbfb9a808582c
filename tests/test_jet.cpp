// SPDX-License-Identifier: BSD-2-Clause
// Jets as a user writes them: every operator mixed with arithmetic types,
// the math functions in the spellings of ordinary C++ (unqualified after a
// using-declaration, and sailopt::), in double and in float. The values and
// derivatives are checked against central differences of the same function
// on plain doubles (the std functions), so a wrong chain rule fails.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "sailopt/core/jet.hpp"

namespace {

// A model-style template: written once for double, used with jets. Every
// mixed operator and every function of the spellings the header documents.
template <class T>
T unqualified(const T& x, const T& y) {
  using std::abs, std::atan2, std::cos, std::exp, std::fabs, std::hypot, std::log, std::max, std::min,
      std::pow, std::sin, std::sqrt, std::tan, std::tanh, std::asin, std::acos, std::atan, std::cbrt,
      std::sinh, std::cosh, std::log10, std::fmin, std::fmax;
  T r = 1.0 / x + x * 2 + 2.0f - y + y / 3 + 3 * x - 1 + (x - 0.5) * (y + 1u);
  r += sin(x) * cos(y) + tan(0.3 * x) + exp(-y) + log(x) + sqrt(x + y) + atan2(y, x) + atan2(1.0, x) +
       atan2(y, 2) + hypot(x, y) + hypot(x, 0.5) + pow(x, 3) + pow(x, 0.5) + pow(2.0, y) + pow(x, y) +
       abs(x - y) + fabs(y - 2.0) + tanh(y) + min(x, y) + max(x, 0.7) + asin(0.5 * y) + acos(0.4 * x) +
       atan(y) + cbrt(x) + sinh(y) + cosh(x) + log10(y) + fmin(0.1, x) + fmax(y, x);
  r *= 1.5;
  r /= 2;
  r -= 0.25f;
  T s = x;
  s *= y;
  s /= x + 1.0;
  s += 1;
  return r + s + (x < y ? x : -x) + (y > 0.5 ? 1.0 : 0.0) + (x == 0.0 ? x : y) + (1 <= x ? x : y);
}
template <class T>
T qualified(const T& x, const T& y) {
  return sailopt::sin(x) * sailopt::exp(y) + sailopt::sqrt(x * y) + sailopt::atan2(y, x) +
         sailopt::pow(x, 2) + sailopt::hypot(x, y) + sailopt::abs(y - x) + sailopt::max(x, 0.9);
}

using J = sailopt::Jet<2, true>;
using Jf = sailopt::Jet<2, true, 2, float>;

// The jet's value, gradient and Hessian at (x, y) against central
// differences of f on doubles: step h for the gradient (error ~h^2 f'''),
// the Hessian from differences of the values (error ~h^2 f'''' / eps h^2).
template <class JetT, class F>
void check_against_differences(F f, double x, double y, double tol_grad, double tol_hess) {
  using S = typename JetT::Value;
  const JetT jx = JetT::variable(S(x), 0), jy = JetT::variable(S(y), 1);
  const JetT r = f(jx, jy);
  const auto fd = [&](double a, double b) { return f(a, b); };
  const double h = 1e-4, scale = std::max(1.0, std::abs(fd(x, y)));
  CHECK(r.v == Approx(fd(x, y)).epsilon(double(std::numeric_limits<S>::epsilon()) * 64));
  const double gx = (fd(x + h, y) - fd(x - h, y)) / (2 * h), gy = (fd(x, y + h) - fd(x, y - h)) / (2 * h);
  CHECK(std::abs(r.g[0] - gx) <= tol_grad * scale);
  CHECK(std::abs(r.g[1] - gy) <= tol_grad * scale);
  const double k = 1e-3;
  const double hxx = (fd(x + k, y) - 2 * fd(x, y) + fd(x - k, y)) / (k * k);
  const double hyy = (fd(x, y + k) - 2 * fd(x, y) + fd(x, y - k)) / (k * k);
  const double hxy = (fd(x + k, y + k) - fd(x + k, y - k) - fd(x - k, y + k) + fd(x - k, y - k)) / (4 * k * k);
  CHECK(std::abs(r.h(0, 0) - hxx) <= tol_hess * scale);
  CHECK(std::abs(r.h(1, 1) - hyy) <= tol_hess * scale);
  CHECK(std::abs(r.h(0, 1) - hxy) <= tol_hess * scale);
  CHECK(r.h(1, 0) == r.h(0, 1));
}

}  // namespace

// Points away from the kinks of abs, min, max (|x - y|, x vs y, x vs 0.7)
// and inside every domain (asin(0.5 y), acos(0.4 x), log10 y).
TEST_CASE("jet: mixed arithmetic and the math functions, unqualified, match central differences") {
  // Central differences in double: gradient error ~h^2 = 1e-8 times the third
  // derivatives (of order 10 here), Hessian ~k^2 + eps/k^2 = 1e-6 + 2e-10.
  const auto f = [](const auto& x, const auto& y) { return unqualified(x, y); };
  check_against_differences<J>(f, 0.8, 1.3, 1e-6, 1e-4);
  check_against_differences<J>(f, 1.7, 0.6, 1e-6, 1e-4);
}

TEST_CASE("jet: sailopt:: qualified functions match central differences and take plain scalars") {
  const auto f = [](const auto& x, const auto& y) { return qualified(x, y); };
  check_against_differences<J>(f, 0.8, 1.3, 1e-6, 1e-4);
  CHECK(sailopt::sin(0.5) == std::sin(0.5));
  CHECK(sailopt::sqrt(2.0f) == std::sqrt(2.0f));
  CHECK(sailopt::max(2.0, 3.0) == 3.0);
}

TEST_CASE("jet: float jets, mixed with double and int constants, match differences to float rounding") {
  // The jet computes in float: relative rounding ~1e-7 per operation over ~60
  // operations, so the derivatives agree to ~1e-5 of the function's scale.
  const auto f = [](const auto& x, const auto& y) { return unqualified(x, y); };
  check_against_differences<Jf>(f, 0.8, 1.3, 2e-5, 2e-4);
  static_assert(std::is_same_v<decltype(Jf(1.0f) * 2.0), Jf>, "a float jet stays float with a double constant");
}

TEST_CASE("jet: pow with integer exponents 0, 1, 2 has finite derivatives at 0") {
  const J x = J::variable(0.0, 0);
  const J p0 = pow(x, 0), p1 = pow(x, 1), p2 = pow(x, 2);
  CHECK(p0.v == 1.0);
  CHECK(p0.g[0] == 0.0);
  CHECK(p1.g[0] == 1.0);
  CHECK(p1.h(0, 0) == 0.0);
  CHECK(p2.g[0] == 0.0);
  CHECK(p2.h(0, 0) == 2.0);
}
