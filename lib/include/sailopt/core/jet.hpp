// SPDX-License-Identifier: BSD-2-Clause
// Forward-mode automatic differentiation with fixed-size derivative storage.
//
// Jet<kDim, true> carries a value, its gradient and its Hessian with respect
// to kDim seeded inputs; Jet<kDim, false> only the value and gradient.
// Jet<kDim, true, kCurved> keeps the Hessian over the first kCurved inputs
// only: for inputs that enter affinely (their Hessian rows are zero), whose
// gradient entries then come in the same pass at a fraction of the cost. The
// last parameter is the scalar every part is stored and computed in (double
// by default; float for a single-precision FPU). Every operation applies the
// chain rule exactly, so the derivatives of the RK4 step map are exact up to
// rounding (no finite differences). No heap: the derivative parts are
// fixed-size arrays.
//
// The Hessian is symmetric, so only its upper triangle is stored, packed row
// by row: (0,0) (0,1) .. (0,c-1) (1,1) .. (c-1,c-1) for c = kCurved,
// c(c+1)/2 entries (15 instead of 25 for c = 5). The operations are plain loops over
// that storage: no expression temporaries, and the packed order is walked
// with one running index.
//
// Writing model code for jets. A jet mixes with any arithmetic type in every
// operator (`1.0 / x`, `x * 2`, `2.0f - x`, `x < 0`), the constant converted
// to the jet's scalar first. The math functions below are found by
// argument-dependent lookup, so a template written for double works for jets
// when it calls them unqualified after a using-declaration,
//   using std::sin;  ...  sin(x)
// or qualified with this namespace, `sailopt::sin(x)` (which also takes a
// plain double or float: the std functions are declared here too).
// `std::sin(x)` on a jet does not compile ("no matching function for call to
// sin(sailopt::Jet...)"): the standard forbids adding overloads to std.
// Comparisons compare values; min, max, abs and fabs return one argument (or
// its negation) with its derivatives, so at a kink they give one side's.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <compare>
#include <concepts>
#include <cstring>
#include <type_traits>
#include <utility>

namespace sailopt {

template <int kDim, bool kSecondOrder, int kCurved = kDim, std::floating_point Scalar = double>
struct Jet {
  static_assert(kDim > 0, "a jet needs at least one seeded input");
  static_assert(kCurved >= 1 && kCurved <= kDim, "the curved inputs are the first 1..kDim");
  static constexpr int kPacked = kSecondOrder ? kCurved * (kCurved + 1) / 2 : 0;
  using Value = Scalar;
  using Gradient = Eigen::Matrix<Scalar, kDim, 1>;

  Scalar v;
  Gradient g;
  [[no_unique_address]] std::array<Scalar, kPacked> hp;  // packed upper triangle of the Hessian

  // Like a double, a default-initialised jet is left unset (`Jet j;`: for
  // storage that is written before it is read) and a value-initialised one
  // is zero (`Jet{}`, `Jet j{}`, `std::array<Jet, n> a{}`).
  Jet() = default;
  Jet(Scalar value) : v(value), g(Gradient::Zero()), hp{} {}  // NOLINT: constants promote implicitly
  // For the operations below, which write every derivative entry: leaves
  // them unset rather than zeroing them first.
  struct Unset {};
  Jet(Scalar value, Unset) : v(value) {}

  // The constant `value`, set in place (no temporary jet copied in). The
  // derivatives are cleared by memset calls, not by unrolled stores: a seed
  // sets one jet per stage input, and each store is an instruction of flash.
  void set_constant(Scalar value) {
    v = value;
    std::memset(static_cast<void*>(g.data()), 0, sizeof(Scalar) * kDim);
    if constexpr (kPacked > 0) std::memset(static_cast<void*>(hp.data()), 0, sizeof(Scalar) * kPacked);
  }

  // The i-th seeded input with value `value`.
  static Jet variable(Scalar value, int i) {
    Jet x(value);
    x.g[i] = Scalar(1);
    return x;
  }

  // Hessian entry (a, b), either triangle.
  Scalar h(int a, int b) const
    requires kSecondOrder
  {
    if (a > b) return h(b, a);
    return hp[a * kCurved - a * (a - 1) / 2 + (b - a)];
  }
};

// A constant that mixes with a jet: any arithmetic type but bool.
template <class A>
concept JetConstant = std::is_arithmetic_v<A> && !std::is_same_v<A, bool>;

// Whether T is a jet: model code uses it to apply the chain rule once to a
// whole scalar function of one argument instead of operation by operation.
template <typename T>
inline constexpr bool kIsJet = false;
template <int kDim, bool kSo, int kC, class S>
inline constexpr bool kIsJet<Jet<kDim, kSo, kC, S>> = true;

// The value of a plain scalar or of a jet, for tests on the value alone.
template <std::floating_point T> T value_of(T x) { return x; }
template <int kDim, bool kSo, int kC, class S>
S value_of(const Jet<kDim, kSo, kC, S>& x) { return x.v; }
// The scalar a plain scalar or a jet computes in: model code converts its
// constants to it, so that a float model never computes in double.
template <class T>
using ScalarOf = decltype(value_of(std::declval<const T&>()));

// The jet type of a two-argument function called with a jet and a jet of
// the same type or a constant (no type otherwise, so the std function on
// two plain scalars is chosen), and either argument as that jet.
template <class A, class B>
struct MixedJetOf {};
template <int kDim, bool kSo, int kC, class S>
struct MixedJetOf<Jet<kDim, kSo, kC, S>, Jet<kDim, kSo, kC, S>> {
  using type = Jet<kDim, kSo, kC, S>;
};
template <int kDim, bool kSo, int kC, class S, JetConstant A>
struct MixedJetOf<Jet<kDim, kSo, kC, S>, A> {
  using type = Jet<kDim, kSo, kC, S>;
};
template <int kDim, bool kSo, int kC, class S, JetConstant A>
struct MixedJetOf<A, Jet<kDim, kSo, kC, S>> {
  using type = Jet<kDim, kSo, kC, S>;
};
template <class A, class B>
using MixedJet = typename MixedJetOf<A, B>::type;
template <class J, class X>
J as_jet(const X& x) {
  if constexpr (kIsJet<X>) {
    return x;
  } else {
    return J(typename J::Value(x));
  }
}

// f(a) for a scalar function f with first and second derivatives d1, d2 at a.v:
// grad = d1 grad a, Hess = d1 Hess a + d2 grad a grad a'.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> chain(const Jet<kDim, kSo, kC, S>& a, std::type_identity_t<S> f, std::type_identity_t<S> d1,
                            std::type_identity_t<S> d2) {
  S ag[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) ag[i] = a.g[i];
  Jet<kDim, kSo, kC, S> r(f, typename Jet<kDim, kSo, kC, S>::Unset{});
  if constexpr (kSo) {
    int k = 0;
    #pragma GCC unroll 32
    for (int i = 0; i < kC; ++i) {
      const S d2gi = d2 * ag[i];
      #pragma GCC unroll 32
      for (int j = i; j < kC; ++j, ++k) r.hp[k] = d1 * a.hp[k] + d2gi * ag[j];
    }
  }
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = d1 * ag[i];
  return r;
}

// f(a, b) with partial derivatives fa, fb and second ones faa, fab, fbb:
// grad = fa ga + fb gb, Hess = fa Ha + fb Hb + faa ga ga' + fab (ga gb' + gb ga') + fbb gb gb'.
// For the two-argument functions (atan2, hypot, pow), which are rare in a
// model's inner loop: one general pass instead of one per function.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> chain2(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b, S f, S fa, S fb, S faa,
                             S fab, S fbb) {
  Jet<kDim, kSo, kC, S> r(f, typename Jet<kDim, kSo, kC, S>::Unset{});
  if constexpr (kSo) {
    int k = 0;
    for (int i = 0; i < kC; ++i) {
      for (int j = i; j < kC; ++j, ++k) {
        r.hp[k] = fa * a.hp[k] + fb * b.hp[k] + faa * a.g[i] * a.g[j] +
                  fab * (a.g[i] * b.g[j] + b.g[i] * a.g[j]) + fbb * b.g[i] * b.g[j];
      }
    }
  }
  for (int i = 0; i < kDim; ++i) r.g[i] = fa * a.g[i] + fb * b.g[i];
  return r;
}

template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator+(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  Jet<kDim, kSo, kC, S> r(a.v + b.v, typename Jet<kDim, kSo, kC, S>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = a.g[i] + b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = a.hp[k] + b.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator-(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  Jet<kDim, kSo, kC, S> r(a.v - b.v, typename Jet<kDim, kSo, kC, S>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = a.g[i] - b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = a.hp[k] - b.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator-(const Jet<kDim, kSo, kC, S>& a) {
  Jet<kDim, kSo, kC, S> r(-a.v, typename Jet<kDim, kSo, kC, S>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = -a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = -a.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator+(const Jet<kDim, kSo, kC, S>& a) {
  return a;
}
// Product rule: grad = a grad b + b grad a, Hess = a Hess b + b Hess a + ga gb' + gb ga'.
// Each entry of the product is formed once and stored into y (kMode 0), or
// added to (+1) or subtracted from (-1) y's: y += a * b without the temporary
// jet and its second pass, to the same last bit. The inputs are read into
// locals first: y may not alias them, but the compiler cannot know, and would
// reload them after every store.
template <int kMode, int kDim, bool kSo, int kC, class S>
void product_into(Jet<kDim, kSo, kC, S>& y, const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  static_assert(kMode == 0 || kMode == 1 || kMode == -1, "product_into stores, adds or subtracts");
  const S av = a.v, bv = b.v;
  S ag[kDim], bg[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) {
    ag[i] = a.g[i];
    bg[i] = b.g[i];
  }
  const auto put = [](S& to, S term) {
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
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator*(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  Jet<kDim, kSo, kC, S> r(S(0), typename Jet<kDim, kSo, kC, S>::Unset{});
  product_into<0>(r, a, b);
  return r;
}
// a^2, cheaper than a * a: grad = 2 a grad a, Hess = 2 a Hess a + 2 ga ga'.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> square(const Jet<kDim, kSo, kC, S>& a) {
  const S av = a.v, twice = S(2) * av;
  S ag[kDim];
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) ag[i] = a.g[i];
  Jet<kDim, kSo, kC, S> r(av * av, typename Jet<kDim, kSo, kC, S>::Unset{});
  if constexpr (kSo) {
    int k = 0;
    #pragma GCC unroll 32
    for (int i = 0; i < kC; ++i) {
      const S gi = S(2) * ag[i];
      #pragma GCC unroll 32
      for (int j = i; j < kC; ++j, ++k) r.hp[k] = twice * a.hp[k] + gi * ag[j];
    }
  }
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = twice * ag[i];
  return r;
}
// y = a * b into y's storage (an assignment from a * b copies a temporary jet).
template <int kDim, bool kSo, int kC, class S>
void assign_product(Jet<kDim, kSo, kC, S>& y, const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  product_into<0>(y, a, b);
}
template <int kDim, bool kSo, int kC, class S>
void add_product(Jet<kDim, kSo, kC, S>& y, const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  product_into<1>(y, a, b);
}
template <int kDim, bool kSo, int kC, class S>
void subtract_product(Jet<kDim, kSo, kC, S>& y, const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  product_into<-1>(y, a, b);
}

// 1/b: d1 = -1/b^2, d2 = 2/b^3.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> reciprocal(const Jet<kDim, kSo, kC, S>& b) {
  const S inv = S(1) / b.v;
  return chain(b, inv, -inv * inv, S(2) * inv * inv * inv);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> operator/(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  return a * reciprocal(b);
}

// In place, without a temporary jet.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S>& operator+=(Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  a.v += b.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] += b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] += b.hp[k];
  return a;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S>& operator-=(Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  a.v -= b.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] -= b.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] -= b.hp[k];
  return a;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S>& operator*=(Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  return a = a * b;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S>& operator/=(Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  return a = a / b;
}
// y += s x.
template <int kDim, bool kSo, int kC, class S>
void add_scaled(Jet<kDim, kSo, kC, S>& y, std::type_identity_t<S> s, const Jet<kDim, kSo, kC, S>& x) {
  y.v += s * x.v;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) y.g[i] += s * x.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < y.kPacked; ++k) y.hp[k] += s * x.hp[k];
}
// y = a + s x, y not aliasing a or x: the same as y = a; add_scaled(y, s, x), in one pass.
template <int kDim, bool kSo, int kC, class S>
void assign_scaled_sum(Jet<kDim, kSo, kC, S>& y, const Jet<kDim, kSo, kC, S>& a, std::type_identity_t<S> s,
                       const Jet<kDim, kSo, kC, S>& x) {
  y.v = a.v + s * x.v;
#pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) y.g[i] = a.g[i] + s * x.g[i];
#pragma GCC unroll 32
  for (int k = 0; k < y.kPacked; ++k) y.hp[k] = a.hp[k] + s * x.hp[k];
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S>& operator*=(Jet<kDim, kSo, kC, S>& a, A constant) {
  const S s = S(constant);
  a.v *= s;
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) a.g[i] *= s;
  #pragma GCC unroll 32
  for (int k = 0; k < a.kPacked; ++k) a.hp[k] *= s;
  return a;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S>& operator/=(Jet<kDim, kSo, kC, S>& a, A constant) {
  return a *= S(1) / S(constant);
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S>& operator+=(Jet<kDim, kSo, kC, S>& a, A constant) {
  a.v += S(constant);
  return a;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S>& operator-=(Jet<kDim, kSo, kC, S>& a, A constant) {
  a.v -= S(constant);
  return a;
}

// Mixed jet-constant arithmetic, cheaper than promoting the constant.
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator*(A constant, const Jet<kDim, kSo, kC, S>& a) {
  const S s = S(constant);
  Jet<kDim, kSo, kC, S> r(s * a.v, typename Jet<kDim, kSo, kC, S>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = s * a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = s * a.hp[k];
  return r;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator*(const Jet<kDim, kSo, kC, S>& a, A constant) {
  return constant * a;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator/(const Jet<kDim, kSo, kC, S>& a, A constant) {
  return (S(1) / S(constant)) * a;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator/(A constant, const Jet<kDim, kSo, kC, S>& b) {
  return S(constant) * reciprocal(b);
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator+(const Jet<kDim, kSo, kC, S>& a, A constant) {
  Jet<kDim, kSo, kC, S> r = a;
  r.v += S(constant);
  return r;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator+(A constant, const Jet<kDim, kSo, kC, S>& a) {
  return a + constant;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator-(const Jet<kDim, kSo, kC, S>& a, A constant) {
  return a + (-S(constant));
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> operator-(A constant, const Jet<kDim, kSo, kC, S>& a) {
  Jet<kDim, kSo, kC, S> r(S(constant) - a.v, typename Jet<kDim, kSo, kC, S>::Unset{});
  #pragma GCC unroll 32
  for (int i = 0; i < kDim; ++i) r.g[i] = -a.g[i];
  #pragma GCC unroll 32
  for (int k = 0; k < r.kPacked; ++k) r.hp[k] = -a.hp[k];
  return r;
}

// Comparisons by value (a jet against a jet or a constant, either order).
template <int kDim, bool kSo, int kC, class S>
auto operator<=>(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  return a.v <=> b.v;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
auto operator<=>(const Jet<kDim, kSo, kC, S>& a, A constant) {
  return a.v <=> S(constant);
}
template <int kDim, bool kSo, int kC, class S>
bool operator==(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  return a.v == b.v;
}
template <int kDim, bool kSo, int kC, class S, JetConstant A>
bool operator==(const Jet<kDim, kSo, kC, S>& a, A constant) {
  return a.v == S(constant);
}

// The std functions on plain scalars, so that `sailopt::sin(x)` takes a
// double or a float as well as a jet.
using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cbrt;
using std::cos;
using std::cosh;
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::hypot;
using std::log;
using std::log10;
using std::max;
using std::min;
using std::pow;
using std::sin;
using std::sinh;
using std::sqrt;
using std::tan;
using std::tanh;

// The one-argument functions, each by chain() with its first and second
// derivatives at the value.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> sqrt(const Jet<kDim, kSo, kC, S>& a) {
  const S r = std::sqrt(a.v);
  return chain(a, r, S(0.5) / r, S(-0.25) / (r * a.v));
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> cbrt(const Jet<kDim, kSo, kC, S>& a) {  // d1 = 1/(3 r^2), d2 = -2/(9 r^5)
  const S r = std::cbrt(a.v), d1 = S(1) / (S(3) * r * r);
  return chain(a, r, d1, S(-6) * d1 * d1 * d1 * r);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> sin(const Jet<kDim, kSo, kC, S>& a) {
  const S s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, s, c, -s);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> cos(const Jet<kDim, kSo, kC, S>& a) {
  const S s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, c, -s, -c);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> tan(const Jet<kDim, kSo, kC, S>& a) {  // d1 = 1 + t^2, d2 = 2 t (1 + t^2)
  const S t = std::tan(a.v), d1 = S(1) + t * t;
  return chain(a, t, d1, S(2) * t * d1);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> asin(const Jet<kDim, kSo, kC, S>& a) {  // d1 = (1 - a^2)^-1/2, d2 = a d1^3
  const S d1 = S(1) / std::sqrt(S(1) - a.v * a.v);
  return chain(a, std::asin(a.v), d1, a.v * d1 * d1 * d1);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> acos(const Jet<kDim, kSo, kC, S>& a) {  // minus asin's derivatives
  const S d1 = S(1) / std::sqrt(S(1) - a.v * a.v);
  return chain(a, std::acos(a.v), -d1, -a.v * d1 * d1 * d1);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> atan(const Jet<kDim, kSo, kC, S>& a) {  // d1 = 1/(1 + a^2), d2 = -2 a d1^2
  const S d1 = S(1) / (S(1) + a.v * a.v);
  return chain(a, std::atan(a.v), d1, S(-2) * a.v * d1 * d1);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> sinh(const Jet<kDim, kSo, kC, S>& a) {
  const S s = std::sinh(a.v), c = std::cosh(a.v);
  return chain(a, s, c, s);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> cosh(const Jet<kDim, kSo, kC, S>& a) {
  const S s = std::sinh(a.v), c = std::cosh(a.v);
  return chain(a, c, s, c);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> tanh(const Jet<kDim, kSo, kC, S>& a) {  // d1 = 1 - t^2, d2 = -2 t d1
  const S t = std::tanh(a.v), d1 = S(1) - t * t;
  return chain(a, t, d1, S(-2) * t * d1);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> exp(const Jet<kDim, kSo, kC, S>& a) {
  const S e = std::exp(a.v);
  return chain(a, e, e, e);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> log(const Jet<kDim, kSo, kC, S>& a) {
  const S inv = S(1) / a.v;
  return chain(a, std::log(a.v), inv, -inv * inv);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> log10(const Jet<kDim, kSo, kC, S>& a) {  // log(a) / ln 10
  const S inv = S(1) / a.v, k = S(1) / std::log(S(10));
  return chain(a, std::log10(a.v), k * inv, -k * inv * inv);
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> abs(const Jet<kDim, kSo, kC, S>& a) {
  return a.v < S(0) ? -a : a;
}
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> fabs(const Jet<kDim, kSo, kC, S>& a) {
  return abs(a);
}

// a^p for a constant p: d1 = p a^(p-1), d2 = p (p-1) a^(p-2); the
// vanishing terms are skipped, so that x^1 and x^2 have finite derivatives at 0.
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> pow(const Jet<kDim, kSo, kC, S>& a, A exponent) {
  const S p = S(exponent);
  if (p == S(0)) return Jet<kDim, kSo, kC, S>(S(1));
  const S d1 = p == S(1) ? S(1) : p * std::pow(a.v, p - S(1));
  const S d2 = p == S(1) ? S(0) : p * (p - S(1)) * (p == S(2) ? S(1) : std::pow(a.v, p - S(2)));
  return chain(a, std::pow(a.v, p), d1, d2);
}
// c^b for a constant c: d1 = c^b ln c, d2 = c^b ln^2 c.
template <int kDim, bool kSo, int kC, class S, JetConstant A>
Jet<kDim, kSo, kC, S> pow(A base, const Jet<kDim, kSo, kC, S>& b) {
  const S f = std::pow(S(base), b.v), l = std::log(S(base));
  return chain(b, f, f * l, f * l * l);
}
// a^b = exp(b ln a): fa = b a^(b-1), fb = a^b ln a, faa = b (b-1) a^(b-2),
// fab = a^(b-1) (1 + b ln a), fbb = a^b ln^2 a.
template <int kDim, bool kSo, int kC, class S>
Jet<kDim, kSo, kC, S> pow(const Jet<kDim, kSo, kC, S>& a, const Jet<kDim, kSo, kC, S>& b) {
  const S f = std::pow(a.v, b.v), l = std::log(a.v), f1 = f / a.v;
  return chain2(a, b, f, b.v * f1, f * l, b.v * (b.v - S(1)) * f1 / a.v, f1 * (S(1) + b.v * l), f * l * l);
}
// atan2(y, x), r = x^2 + y^2: fy = x/r, fx = -y/r, fyy = -2xy/r^2,
// fyx = (y^2 - x^2)/r^2, fxx = 2xy/r^2.
template <class Y, class X, class J = MixedJet<Y, X>>
J atan2(const Y& y_in, const X& x_in) {
  using S = typename J::Value;
  const J y = as_jet<J>(y_in), x = as_jet<J>(x_in);
  const S r = x.v * x.v + y.v * y.v, r2 = r * r, xy2 = S(2) * x.v * y.v;
  return chain2(y, x, std::atan2(y.v, x.v), x.v / r, -y.v / r, -xy2 / r2, (y.v * y.v - x.v * x.v) / r2, xy2 / r2);
}
// hypot(a, b) = h: fa = a/h, fb = b/h, faa = b^2/h^3, fab = -ab/h^3, fbb = a^2/h^3.
template <class A, class B, class J = MixedJet<A, B>>
J hypot(const A& a_in, const B& b_in) {
  using S = typename J::Value;
  const J a = as_jet<J>(a_in), b = as_jet<J>(b_in);
  const S h = std::hypot(a.v, b.v), h3 = h * h * h;
  return chain2(a, b, h, a.v / h, b.v / h, b.v * b.v / h3, -a.v * b.v / h3, a.v * a.v / h3);
}
template <class A, class B, class J = MixedJet<A, B>>
J min(const A& a, const B& b) {
  return b < a ? as_jet<J>(b) : as_jet<J>(a);
}
template <class A, class B, class J = MixedJet<A, B>>
J max(const A& a, const B& b) {
  return a < b ? as_jet<J>(b) : as_jet<J>(a);
}
// As std::fmin and std::fmax: a NaN argument gives the other one.
template <class A, class B, class J = MixedJet<A, B>>
J fmin(const A& a, const B& b) {
  return (b < a || !(a == a)) ? as_jet<J>(b) : as_jet<J>(a);
}
template <class A, class B, class J = MixedJet<A, B>>
J fmax(const A& a, const B& b) {
  return (a < b || !(a == a)) ? as_jet<J>(b) : as_jet<J>(a);
}

// The same for plain scalars, so that model code can call them for any T.
template <std::floating_point T> T square(T x) { return x * x; }
template <std::floating_point T> void add_scaled(T& y, std::type_identity_t<T> s, T x) { y += s * x; }
template <std::floating_point T> void assign_scaled_sum(T& y, T a, std::type_identity_t<T> s, T x) { y = a + s * x; }
template <std::floating_point T> void assign_product(T& y, T a, T b) { y = a * b; }
template <std::floating_point T> void add_product(T& y, T a, T b) { y += a * b; }
template <std::floating_point T> void subtract_product(T& y, T a, T b) { y -= a * b; }

}  // namespace sailopt
