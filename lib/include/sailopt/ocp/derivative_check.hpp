// SPDX-License-Identifier: BSD-2-Clause
// A check a user runs on a new model before solving with it: the AD's
// first and second derivatives of every stage (F, l_i, g_i over v = (x_i,
// u_i)) and of l_N (over x_N) against central differences, at given points
// or at seeded random points around the problem's guess.
//
// Jacobians: column k of dF/dv, dl/dv, dg/dv against (f(v + h e_k) -
// f(v - h e_k)) / 2h. Hessians: column k of the weighted Hessian
// cost_weight l'' + w'F'' + mu'g'' (random weights, so that no function's
// curvature cancels another's) against the central difference of the AD's
// exact gradient of the same sum. The gradient is exact in every input,
// the Hessian only over the seeded ones (P::kSeeded), so a nonzero
// difference column of an unseeded input is a dependence the mask hides:
// the result names that input. The truncation error of both differences is
// O(h^2 f'''), the rounding error O(eps f / h): h = 1e-6 (1 + |v_k|) keeps
// both near 1e-8 relative on smooth models, well inside the tolerance.
// In the problem's scalar: step and tolerance p = 1/4 (settings.hpp; float
// h = 1.5e-4, tolerance 1.5e-3), the rounding allowance in its epsilon. A
// float difference of O(10) values resolves no better than ~1e-2 of a unit
// slope: check a model generic in its scalar on its double instance too.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "sailopt/core/settings.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"
#include "sailopt/ocp/stage.hpp"

namespace sailopt {

template <std::floating_point Scalar = double>
struct BasicDerivativeCheckSettings {
  int points = 3;               // seeded random points (the overload without a point)
  std::uint64_t seed = 1;       // of those points and of the weights
  Scalar spread = Scalar(0.1);  // a random point: v + spread (1 + |v|) U(-1, 1) around the guess
  Scalar step = carried<Scalar>(1e-6, 1);       // h = step (1 + |v_k|)
  Scalar tolerance = carried<Scalar>(1e-5, 1);  // |ad - fd| <= tolerance (1 + max |fd| of that block)
};
using DerivativeCheckSettings = BasicDerivativeCheckSettings<double>;

enum class [[nodiscard]] DerivativeCheckStatus : unsigned char {
  kOk,
  kMaskHidesDependence,  // `input` is unseeded (kSeeded false) but some stage function is curved in it
  kWrongJacobian,        // the AD's first derivative in `input` differs from the differences
  kWrongHessian,         // the AD's second derivative in `input` (seeded) differs from the differences
  kEvaluationFailure,    // the model failed at a point of `stage` (its Status in the NLP's last_eval_status())
};

constexpr const char* to_string(DerivativeCheckStatus s) {
  switch (s) {
    case DerivativeCheckStatus::kOk: return "ok";
    case DerivativeCheckStatus::kMaskHidesDependence: return "mask_hides_dependence";
    case DerivativeCheckStatus::kWrongJacobian: return "wrong_jacobian";
    case DerivativeCheckStatus::kWrongHessian: return "wrong_hessian";
    case DerivativeCheckStatus::kEvaluationFailure: return "evaluation_failure";
  }
  return "unknown";
}

template <std::floating_point Scalar = double>
struct [[nodiscard]] BasicDerivativeCheckResult {
  DerivativeCheckStatus status = DerivativeCheckStatus::kOk;
  int stage = -1;  // the first failing stage (kN: the terminal cost), -1 if none
  int input = -1;  // its input: k < kNx is x[k], otherwise u[k - kNx]; -1 if none
  int points = 0;  // points checked
  Scalar jacobian_error = 0;  // largest |ad - fd| / (1 + max |fd|) seen
  Scalar hessian_error = 0;
  bool ok() const { return status == DerivativeCheckStatus::kOk; }
};
using DerivativeCheckResult = BasicDerivativeCheckResult<double>;

namespace detail {
// splitmix64: the same sequence on every platform, no state beyond 64 bits.
struct CheckRandom {
  std::uint64_t state;
  double uniform() {  // in [-1, 1), rounded once to the caller's scalar
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return 2.0 * static_cast<double>(z >> 11) * 0x1.0p-53 - 1.0;
  }
};

// An AD derivative column against its differences, relative to the
// column's size; the largest error seen is kept in `worst`. `differenced`
// is the size of what was differenced: its rounding, kRoundingUlps ulps
// divided by h, is allowed on top (steep models, such as the sailboat's
// stall exponentials far from its guess, reach values of 1e7).
inline constexpr double kRoundingUlps = 1e3;
template <class Fd, class Ad, class S>
bool agrees(const Fd& fd, const Ad& ad, S differenced, std::type_identity_t<S> h, std::type_identity_t<S> tolerance,
            S& worst) {
  const S size = S(1) + fd.cwiseAbs().maxCoeff();
  const S error = (ad - fd).cwiseAbs().maxCoeff() / size;
  worst = std::max(worst, error);
  const S rounding = S(kRoundingUlps) * std::numeric_limits<S>::epsilon() * differenced / h;
  return error <= tolerance + rounding / size;
}

template <class Nlp>
class DerivativeChecker {
  using P = typename Nlp::Problem;
  using S = typename Nlp::Scalar;
  static constexpr int kNx = P::kNx, kNg = P::kNg, kIn = StageLayout<P>::kIn;
  using Input = Eigen::Matrix<S, kIn, 1>;
  // One block of a stage's outputs: F (kNx rows), l (1), g (kNg).
  using Outputs = Eigen::Matrix<S, kNx + 1 + kNg, 1>;
  using Status = typename P::Status;
  using Result = BasicDerivativeCheckResult<S>;

 public:
  DerivativeChecker(Nlp& nlp, const BasicDerivativeCheckSettings<S>& s) : nlp_(nlp), s_(s), random_{s.seed} {}

  // Every stage and the terminal cost at the trajectory x.
  void at(const typename Nlp::Vector& x, Result& r) {
    for (int i = 0; i < Nlp::kN && r.ok(); ++i) stage(i, Nlp::stage_input(x, i), r);
    if (r.ok()) terminal(Nlp::state(x, Nlp::kN), r);
    ++r.points;
  }
  // A random point around x: each input moved by spread (1 + |v|) U(-1, 1).
  typename Nlp::Vector perturbed(const typename Nlp::Vector& x) {
    typename Nlp::Vector y = x;
    for (int k = 0; k < y.size(); ++k) y[k] += s_.spread * (S(1) + std::abs(y[k])) * S(random_.uniform());
    return y;
  }

 private:
  bool fail(Result& r, DerivativeCheckStatus status, int stage, int input) {
    r.status = status;
    r.stage = stage;
    r.input = input;
    return false;
  }
  bool values(int i, const Input& v, Outputs& out) {
    Values<S, P::kNx> x;
    Values<S, P::kNu> u;
    for (int k = 0; k < kNx; ++k) x[k] = v[k];
    for (int k = 0; k < P::kNu; ++k) u[k] = v[kNx + k];
    StageValues<P, S> s;
    if (evaluate_stage(nlp_.problem(), nlp_.stage(i), x, u, s) != Status::kOk) return false;
    for (int k = 0; k < kNx; ++k) out[k] = s.next[k];
    out[kNx] = s.cost;
    for (int j = 0; j < kNg; ++j) out[kNx + 1 + j] = s.g[j];
    return true;
  }
  // The AD's Jacobian of (F, l, g) and the gradient of the weighted sum.
  bool gradients(int i, const Input& v, Eigen::Matrix<S, kNx + 1 + kNg, kIn>& jac, Input& weighted_gradient) {
    StageDerivatives<P> d;
    if (stage_derivatives<false>(nlp_.problem(), nlp_.stage(i), v, S(1), w_, mu_, d) != Status::kOk) return false;
    jac.template topRows<kNx>() = d.jacobian;
    jac.row(kNx) = d.cost_gradient.transpose();
    if constexpr (kNg > 0) jac.template bottomRows<kNg>() = d.g_jacobian;
    weighted_gradient = cost_weight_ * d.cost_gradient + d.jacobian.transpose() * w_;
    if constexpr (kNg > 0) weighted_gradient += d.g_jacobian.transpose() * mu_;
    return true;
  }
  S step(S v) const { return s_.step * (S(1) + std::abs(v)); }

  void stage(int i, const Input& v, Result& r) {
    for (int k = 0; k < kNx; ++k) w_[k] = S(random_.uniform());
    for (int j = 0; j < kNg; ++j) mu_[j] = S(random_.uniform());
    cost_weight_ = S(1.0 + 0.5 * random_.uniform());
    StageDerivatives<P> d;
    if (stage_derivatives<true>(nlp_.problem(), nlp_.stage(i), v, cost_weight_, w_, mu_, d) != Status::kOk) {
      (void)fail(r, DerivativeCheckStatus::kEvaluationFailure, i, -1);
      return;
    }
    const auto hessian = dense_hessian(d);
    Eigen::Matrix<S, kNx + 1 + kNg, kIn> jac, scratch;
    Input g_plus, g_minus;
    if (!gradients(i, v, jac, g_plus)) {
      (void)fail(r, DerivativeCheckStatus::kEvaluationFailure, i, -1);
      return;
    }
    for (int k = 0; k < kIn; ++k) {
      const S h = step(v[k]);
      Input plus = v, minus = v;
      plus[k] += h;
      minus[k] -= h;
      Outputs fp, fm;
      if (!values(i, plus, fp) || !values(i, minus, fm) || !gradients(i, plus, scratch, g_plus) ||
          !gradients(i, minus, scratch, g_minus)) {
        (void)fail(r, DerivativeCheckStatus::kEvaluationFailure, i, k);
        return;
      }
      const Outputs fd_column = (fp - fm) / (S(2) * h);
      const S outputs = std::max(fp.cwiseAbs().maxCoeff(), fm.cwiseAbs().maxCoeff());
      if (!agrees(fd_column, jac.col(k), outputs, h, s_.tolerance, r.jacobian_error)) {
        (void)fail(r, DerivativeCheckStatus::kWrongJacobian, i, k);
        return;
      }
      const Input fd_hessian = (g_plus - g_minus) / (S(2) * h);
      const S slopes = std::max(g_plus.cwiseAbs().maxCoeff(), g_minus.cwiseAbs().maxCoeff());
      if (!agrees(fd_hessian, hessian.col(k), slopes, h, s_.tolerance, r.hessian_error)) {
        const bool seeded = P::kSeeded[k];
        (void)fail(r, seeded ? DerivativeCheckStatus::kWrongHessian : DerivativeCheckStatus::kMaskHidesDependence,
                   i, k);
        return;
      }
    }
  }

  void terminal(const Eigen::Matrix<S, kNx, 1>& x, Result& r) {
    const auto stage = nlp_.stage(Nlp::kN);
    const auto derivatives = [&](const Eigen::Matrix<S, kNx, 1>& at, TerminalDerivatives<P>& t) {
      return terminal_derivatives<true>(nlp_.problem(), stage, at, S(1), t) == Status::kOk;
    };
    const auto value = [&](const Eigen::Matrix<S, kNx, 1>& at, S& l) {
      Values<S, kNx> xa;
      for (int k = 0; k < kNx; ++k) xa[k] = at[k];
      l = nlp_.problem().terminal_cost(stage, xa);
      return std::isfinite(l);
    };
    TerminalDerivatives<P> t, tp, tm;
    if (!derivatives(x, t)) {
      (void)fail(r, DerivativeCheckStatus::kEvaluationFailure, Nlp::kN, -1);
      return;
    }
    for (int k = 0; k < kNx; ++k) {
      const S h = step(x[k]);
      Eigen::Matrix<S, kNx, 1> plus = x, minus = x;
      plus[k] += h;
      minus[k] -= h;
      S lp, lm;
      if (!value(plus, lp) || !value(minus, lm) || !derivatives(plus, tp) || !derivatives(minus, tm)) {
        (void)fail(r, DerivativeCheckStatus::kEvaluationFailure, Nlp::kN, k);
        return;
      }
      const Eigen::Matrix<S, 1, 1> fd{(lp - lm) / (S(2) * h)}, ad{t.gradient[k]};
      if (!agrees(fd, ad, std::max(std::abs(lp), std::abs(lm)), h, s_.tolerance, r.jacobian_error)) {
        (void)fail(r, DerivativeCheckStatus::kWrongJacobian, Nlp::kN, k);
        return;
      }
      const Eigen::Matrix<S, kNx, 1> fd_hessian = (tp.gradient - tm.gradient) / (S(2) * h);
      const S slopes = std::max(tp.gradient.cwiseAbs().maxCoeff(), tm.gradient.cwiseAbs().maxCoeff());
      if (!agrees(fd_hessian, t.hessian.col(k), slopes, h, s_.tolerance, r.hessian_error)) {
        (void)fail(r, P::kSeeded[k] ? DerivativeCheckStatus::kWrongHessian : DerivativeCheckStatus::kMaskHidesDependence,
                   Nlp::kN, k);
        return;
      }
    }
  }

  Nlp& nlp_;
  BasicDerivativeCheckSettings<S> s_;
  CheckRandom random_;
  Eigen::Matrix<S, kNx, 1> w_ = Eigen::Matrix<S, kNx, 1>::Zero();
  Eigen::Matrix<S, kNg, 1> mu_ = Eigen::Matrix<S, kNg, 1>::Zero();
  S cost_weight_ = 1;
};
}  // namespace detail

// At the trajectory x (x_0, u_0, ..., x_N as ShootingNlp orders it).
template <class P>
BasicDerivativeCheckResult<ProblemScalar<P>> check_derivatives(
    ShootingNlp<P>& nlp, const typename ShootingNlp<P>::Vector& x,
    const BasicDerivativeCheckSettings<ProblemScalar<P>>& s = {}) {
  BasicDerivativeCheckResult<ProblemScalar<P>> r;
  detail::DerivativeChecker<ShootingNlp<P>>(nlp, s).at(x, r);
  return r;
}

// At s.points seeded random points around the problem's guess (its
// controls simulated from x_0), each input moved by up to spread (1 + |v|).
template <class P>
BasicDerivativeCheckResult<ProblemScalar<P>> check_derivatives(
    ShootingNlp<P>& nlp, const BasicDerivativeCheckSettings<ProblemScalar<P>>& s = {}) {
  BasicDerivativeCheckResult<ProblemScalar<P>> r;
  typename ShootingNlp<P>::Vector guess;
  if (!nlp.initial_guess(guess)) {
    r.status = DerivativeCheckStatus::kEvaluationFailure;
    return r;
  }
  detail::DerivativeChecker<ShootingNlp<P>> checker(nlp, s);
  for (int n = 0; n < s.points && r.ok(); ++n) checker.at(checker.perturbed(guess), r);
  return r;
}

}  // namespace sailopt
