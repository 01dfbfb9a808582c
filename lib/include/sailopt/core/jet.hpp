// SPDX-License-Identifier: BSD-2-Clause
// Forward-mode automatic differentiation with fixed-size derivative storage.
//
// Jet<kDim, true> carries a value, its gradient and its Hessian with respect
// to kDim seeded inputs; Jet<kDim, false> only the value and gradient.
// Jet<kDim, true, kCurved> keeps the Hessian over the first kCurved inputs
// only: for inputs that enter affinely (their Hessian rows are zero), whose
// gradient entries then come in the same pass at a fraction of the cost. Every
// operation applies the chain rule exactly, so the derivatives of the RK4
// step map are exact up to rounding (no finite differences). No heap: the
// derivative parts are fixed-size arrays.
//
// The Hessian is symmetric, so only its upper triangle is stored, packed row
// by row: (0,0) (0,1) .. (0,c-1) (1,1) .. (c-1,c-1) for c = kCurved,
// c(c+1)/2 entries (15 instead of 25 for c = 5). The operations are plain loops over
// that storage: no expression temporaries, and the packed order is walked
// with one running index.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <concepts>
#include <cstring>

namespace sailopt {

template <int kDim, bool kSecondOrder, int kCurved = kDim>
struct Jet {
  static_assert(kDim > 0, "a jet needs at least one seeded input");
  static_assert(kCurved >= 1 && kCurved <= kDim, "the curved inputs are the first 1..kDim");
  static constexpr int kPacked = kSecondOrder ? kCurved * (kCurved + 1) / 2 : 0;
  using Gradient = Eigen::Matrix<double, kDim, 1>;

  double v;
  Gradient g;
  [[no_unique_address]] std::array<double, kPacked> hp;  // packed upper triangle of the Hessian

  // Like a double, a default-initialised jet is left unset (`Jet j;`: for
  // storage that is written before it is read) and a value-initialised one
  // is zero (`Jet{}`, `Jet j{}`, `std::array<Jet, n> a{}`).
  Jet() = default;
  Jet(double value) : v(value), g(Gradient::Zero()), hp{} {}  // NOLINT: constants promote implicitly
  // For the operations below, which write every derivative entry: leaves
  // them unset rather than zeroing them first.
  struct Unset {};
  Jet(double value, Unset) : v(value) {}

  // The constant `value`, set in place (no temporary jet copied in). The
  // derivatives are cleared by memset calls, not by unrolled stores: a seed
  // sets one jet per stage input, and each store is an instruction of flash.
  void set_constant(double value) {
    v = value;
    std::memset(static_cast<void*>(g.data()), 0, sizeof(double) * kDim);
    if constexpr (kPacked > 0) std::memset(static_cast<void*>(hp.data()), 0, sizeof(double) * kPacked);
  }

  // The i-th seeded input with value `value`.
  static Jet variable(double value, int i) {
    Jet x(value);
    x.g[i] = 1.0;
    return x;
  }

  // Hessian entry (a, b), either triangle.
  double h(int a, int b) const
    requires kSecondOrder
  {
    if (a > b) return h(b, a);
    return hp[a * kCurved - a * (a - 1) / 2 + (b - a)];
  }
};

// f(a) for a scalar function f with first and second derivatives d1, d2 at a.v:
// grad = d1 grad a, Hess = d1 Hess a + d2 grad a grad a'.
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> chain(const Jet<kDim, kSo, kC>& a, double f, double d1, double d2) {
  double ag[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) ag[i] = a.g[i];
  Jet<kDim, kSo, kC> r(f, typename Jet<kDim, kSo, kC>::Unset{});
  if constexpr (kSo) {
    int k = 0;
    #pragma GCC unroll 32
    for (int i = 0; i < kC; ++i) {
      const double d2gi = d2 * ag[i];
      #pragma GCC unroll 32
      for (int j = i; j < kC; ++j, ++k) r.hp[k] = d1 * a.hp[k] + d2gi * ag[j];
    }
  }
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = d1 * ag[i];
  return r;
}

template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator+(const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  Jet<kDim, kSo, kC> r(a.v + b.v, typename Jet<kDim, kSo, kC>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = a.g[i] + b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = a.hp[k] + b.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator-(const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  Jet<kDim, kSo, kC> r(a.v - b.v, typename Jet<kDim, kSo, kC>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = a.g[i] - b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = a.hp[k] - b.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator-(const Jet<kDim, kSo, kC>& a) {
  Jet<kDim, kSo, kC> r(-a.v, typename Jet<kDim, kSo, kC>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = -a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = -a.hp[k];
  return r;
}
// Product rule: grad = a grad b + b grad a, Hess = a Hess b + b Hess a + ga gb' + gb ga'.
// Each entry of the product is formed once and stored into y (kMode 0), or
// added to (+1) or subtracted from (-1) y's: y += a * b without the temporary
// jet and its second pass, to the same last bit. The inputs are read into
// locals first: y may not alias them, but the compiler cannot know, and would
// reload them after every store.
template <int kMode, int kDim, bool kSo, int kC>
void product_into(Jet<kDim, kSo, kC>& y, const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  static_assert(kMode == 0 || kMode == 1 || kMode == -1, "product_into stores, adds or subtracts");
  const double av = a.v, bv = b.v;
  double ag[kDim], bg[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) {
    ag[i] = a.g[i];
    bg[i] = b.g[i];
  }
  const auto put = [](double& to, double term) {
    if constexpr (kMode == 0) {
      to = term;
    } else if constexpr (kMode > 0) {
      to += term;
    } else {
      to -= term;
    }
  };
  put(y.v, av * bv);
  if constexpr (kSo) {
    int k = 0;
    #pragma GCC unroll 32
    for (int i = 0; i < kC; ++i) {
      #pragma GCC unroll 32
      for (int j = i; j < kC; ++j, ++k) put(y.hp[k], av * b.hp[k] + bv * a.hp[k] + (ag[i] * bg[j] + ag[j] * bg[i]));
    }
  }
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) put(y.g[i], av * bg[i] + bv * ag[i]);
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator*(const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  Jet<kDim, kSo, kC> r(0.0, typename Jet<kDim, kSo, kC>::Unset{});
  product_into<0>(r, a, b);
  return r;
}
// a^2, cheaper than a * a: grad = 2 a grad a, Hess = 2 a Hess a + 2 ga ga'.
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> square(const Jet<kDim, kSo, kC>& a) {
  const double av = a.v, twice = 2.0 * av;
  double ag[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) ag[i] = a.g[i];
  Jet<kDim, kSo, kC> r(av * av, typename Jet<kDim, kSo, kC>::Unset{});
  if constexpr (kSo) {
    int k = 0;
    #pragma GCC unroll 32
    for (int i = 0; i < kC; ++i) {
      const double gi = 2.0 * ag[i];
      #pragma GCC unroll 32
      for (int j = i; j < kC; ++j, ++k) r.hp[k] = twice * a.hp[k] + gi * ag[j];
    }
  }
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = twice * ag[i];
  return r;
}
// y = a * b into y's storage (an assignment from a * b copies a temporary jet).
template <int kDim, bool kSo, int kC>
void assign_product(Jet<kDim, kSo, kC>& y, const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  product_into<0>(y, a, b);
}
template <int kDim, bool kSo, int kC>
void add_product(Jet<kDim, kSo, kC>& y, const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  product_into<1>(y, a, b);
}
template <int kDim, bool kSo, int kC>
void subtract_product(Jet<kDim, kSo, kC>& y, const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  product_into<-1>(y, a, b);
}

template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator/(const Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  const double inv = 1.0 / b.v;
  return a * chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}

// In place, without a temporary jet.
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC>& operator+=(Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  a.v += b.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] += b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] += b.hp[k];
  return a;
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC>& operator-=(Jet<kDim, kSo, kC>& a, const Jet<kDim, kSo, kC>& b) {
  a.v -= b.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] -= b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] -= b.hp[k];
  return a;
}
// y += s x.
template <int kDim, bool kSo, int kC>
void add_scaled(Jet<kDim, kSo, kC>& y, double s, const Jet<kDim, kSo, kC>& x) {
  y.v += s * x.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) y.g[i] += s * x.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < y.kPacked; ++k) y.hp[k] += s * x.hp[k];
}
// y = a + s x, y not aliasing a or x: the same as y = a; add_scaled(y, s, x), in one pass.
template <int kDim, bool kSo, int kC>
void assign_scaled_sum(Jet<kDim, kSo, kC>& y, const Jet<kDim, kSo, kC>& a, double s, const Jet<kDim, kSo, kC>& x) {
  y.v = a.v + s * x.v;
#pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) y.g[i] = a.g[i] + s * x.g[i];
#pragma GCC unroll 32
  for (int k = 0; k < y.kPacked; ++k) y.hp[k] = a.hp[k] + s * x.hp[k];
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC>& operator*=(Jet<kDim, kSo, kC>& a, double s) {
  a.v *= s;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] *= s;
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] *= s;
  return a;
}

// Mixed jet-constant arithmetic, cheaper than promoting the constant.
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator*(double s, const Jet<kDim, kSo, kC>& a) {
  Jet<kDim, kSo, kC> r(s * a.v, typename Jet<kDim, kSo, kC>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = s * a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = s * a.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator*(const Jet<kDim, kSo, kC>& a, double s) { return s * a; }
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator+(const Jet<kDim, kSo, kC>& a, double s) {
  Jet<kDim, kSo, kC> r = a;
  r.v += s;
  return r;
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator+(double s, const Jet<kDim, kSo, kC>& a) { return a + s; }
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator-(const Jet<kDim, kSo, kC>& a, double s) { return a + (-s); }
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> operator-(double s, const Jet<kDim, kSo, kC>& a) {
  Jet<kDim, kSo, kC> r(s - a.v, typename Jet<kDim, kSo, kC>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = -a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = -a.hp[k];
  return r;
}

template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> sqrt(const Jet<kDim, kSo, kC>& a) {
  const double r = std::sqrt(a.v);
  return chain(a, r, 0.5 / r, -0.25 / (r * a.v));
}

template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> sin(const Jet<kDim, kSo, kC>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, s, c, -s);
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> cos(const Jet<kDim, kSo, kC>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, c, -s, -c);
}
template <int kDim, bool kSo, int kC>
Jet<kDim, kSo, kC> exp(const Jet<kDim, kSo, kC>& a) {
  const double e = std::exp(a.v);
  return chain(a, e, e, e);
}

// Whether T is a jet: model code uses it to apply the chain rule once to a
// whole scalar function of one argument instead of operation by operation.
template <typename T>
inline constexpr bool kIsJet = false;
template <int kDim, bool kSo, int kC>
inline constexpr bool kIsJet<Jet<kDim, kSo, kC>> = true;

// The same for plain scalars, so that model code can call them for any T.
inline double square(double x) { return x * x; }
inline float square(float x) { return x * x; }
template <std::floating_point T> void add_scaled(T& y, double s, T x) { y += s * x; }
template <std::floating_point T> void assign_scaled_sum(T& y, T a, double s, T x) { y = a + s * x; }
template <std::floating_point T> void assign_product(T& y, T a, T b) { y = a * b; }
template <std::floating_point T> void add_product(T& y, T a, T b) { y += a * b; }
template <std::floating_point T> void subtract_product(T& y, T a, T b) { y -= a * b; }

// The value of a plain scalar or of a jet, for tests on the value alone.
inline double value_of(double x) { return x; }
inline float value_of(float x) { return x; }
template <int kDim, bool kSo, int kC>
double value_of(const Jet<kDim, kSo, kC>& x) { return x.v; }

}  // namespace sailopt
