// Forward-mode automatic differentiation with fixed-size derivative storage.
//
// Jet<kDim, true> carries a value, its gradient and its Hessian with respect
// to kDim seeded inputs; Jet<kDim, false> only the value and gradient. Every
// operation applies the chain rule exactly, so the derivatives of the RK4
// step map are exact up to rounding (no finite differences). No heap: the
// derivative parts are fixed-size Eigen matrices.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace sailopt {

template <int kDim, bool kSecondOrder>
struct Jet {
  static_assert(kDim > 0, "a jet needs at least one seeded input");
  static constexpr int kHess = kSecondOrder ? kDim : 0;
  using Gradient = Eigen::Matrix<double, kDim, 1>;
  using Hessian = Eigen::Matrix<double, kHess, kHess>;

  double v = 0.0;
  Gradient g = Gradient::Zero();
  Hessian h = Hessian::Zero();

  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly

  // The i-th seeded input with value `value`.
  static Jet variable(double value, int i) {
    Jet x(value);
    x.g[i] = 1.0;
    return x;
  }
};

// f(a) for a scalar function f with first and second derivatives d1, d2 at a.v.
template <int kDim, bool kSo>
Jet<kDim, kSo> chain(const Jet<kDim, kSo>& a, double f, double d1, double d2) {
  Jet<kDim, kSo> r(f);
  r.g = d1 * a.g;
  if constexpr (kSo) r.h = d1 * a.h + d2 * a.g * a.g.transpose();
  return r;
}

template <int kDim, bool kSo>
Jet<kDim, kSo> operator+(const Jet<kDim, kSo>& a, const Jet<kDim, kSo>& b) {
  Jet<kDim, kSo> r(a.v + b.v);
  r.g = a.g + b.g;
  if constexpr (kSo) r.h = a.h + b.h;
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator-(const Jet<kDim, kSo>& a, const Jet<kDim, kSo>& b) {
  Jet<kDim, kSo> r(a.v - b.v);
  r.g = a.g - b.g;
  if constexpr (kSo) r.h = a.h - b.h;
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator-(const Jet<kDim, kSo>& a) {
  Jet<kDim, kSo> r(-a.v);
  r.g = -a.g;
  if constexpr (kSo) r.h = -a.h;
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator*(const Jet<kDim, kSo>& a, const Jet<kDim, kSo>& b) {
  Jet<kDim, kSo> r(a.v * b.v);
  r.g = a.v * b.g + b.v * a.g;
  if constexpr (kSo) {
    const auto outer = (a.g * b.g.transpose()).eval();
    r.h = a.v * b.h + b.v * a.h + outer + outer.transpose();
  }
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator/(const Jet<kDim, kSo>& a, const Jet<kDim, kSo>& b) {
  const double inv = 1.0 / b.v;
  return a * chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}

// Mixed jet-constant arithmetic, cheaper than promoting the constant.
template <int kDim, bool kSo>
Jet<kDim, kSo> operator*(double s, const Jet<kDim, kSo>& a) {
  Jet<kDim, kSo> r(s * a.v);
  r.g = s * a.g;
  if constexpr (kSo) r.h = s * a.h;
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator*(const Jet<kDim, kSo>& a, double s) { return s * a; }
template <int kDim, bool kSo>
Jet<kDim, kSo> operator+(const Jet<kDim, kSo>& a, double s) {
  Jet<kDim, kSo> r = a;
  r.v += s;
  return r;
}
template <int kDim, bool kSo>
Jet<kDim, kSo> operator+(double s, const Jet<kDim, kSo>& a) { return a + s; }
template <int kDim, bool kSo>
Jet<kDim, kSo> operator-(const Jet<kDim, kSo>& a, double s) { return a + (-s); }
template <int kDim, bool kSo>
Jet<kDim, kSo> operator-(double s, const Jet<kDim, kSo>& a) { return (-a) + s; }

template <int kDim, bool kSo>
Jet<kDim, kSo> sqrt(const Jet<kDim, kSo>& a) {
  const double r = std::sqrt(a.v);
  return chain(a, r, 0.5 / r, -0.25 / (r * a.v));
}
template <int kDim, bool kSo>
Jet<kDim, kSo> exp(const Jet<kDim, kSo>& a) {
  const double e = std::exp(a.v);
  return chain(a, e, e, e);
}

// The value of a plain scalar or of a jet, for tests on the value alone.
inline double value_of(double x) { return x; }
inline float value_of(float x) { return x; }
template <int kDim, bool kSo>
double value_of(const Jet<kDim, kSo>& x) { return x.v; }

}  // namespace sailopt
