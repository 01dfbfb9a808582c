// SPDX-License-Identifier: BSD-2-Clause
// Ipopt on any dense NLP of lib's nlp.hpp interface that also lists its
// sparsity (kJacobianNonzeros, kHessianNonzeros, jacobian_structure(),
// hessian_structure(): lower triangle, row >= col): the same function values
// and the same exact first and second derivatives the SQP uses, so a
// difference between the two solvers is a difference of algorithm only.
// The values passed to Ipopt come from the NLP's sparse derivatives when it
// has them (ShootingNlp::sparse_gradients, sparse_hessian: any N, on the
// heap), else from its dense matrices read at the structural positions;
// MUMPS factorises only those.
//
// Fixed variables (x_l = x_u, a fixed x_0): Ipopt 3.11 takes them out of
// the problem and returns zero bound multipliers for them, so its point
// would show a stationarity residual of the size of their costates. Any
// multiplier is admissible for a variable fixed by both bounds; the one of
// the KKT point makes its stationarity row zero, and finalize's result
// carries that one (y_bound_j = -(grad f + J'y)_j).
//
// Ipopt (3.11, TNLP interface) solves
//   min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u
// with Lagrangian obj_factor f + lambda'g - z_L'(x - x_l) + z_U'(x - x_u),
// z_L, z_U >= 0. nlp.hpp's convention is L = f + y'c + y_bound'x, so
//   y = lambda,  y_bound = z_U - z_L.
// Rows 0..kEq-1 are equalities (g_l = g_u = 0), the rest take
// inequality_bounds(); infinite bounds become Ipopt's +-1e19 "no bound".
#pragma once

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "kkt.hpp"

namespace sailopt {

// Ipopt's options. Default-constructed: Ipopt's own defaults, as a user who
// does not tune Ipopt runs it (tol 1e-8, mu_init 0.1, bound relaxation 1e-8,
// the "acceptable" exit after 15 iterations at 1e-6). crosscheck(): the
// tighter settings of the cross-check and the tests, which compare KKT
// points digit by digit.
struct IpoptOptions {
  // Ipopt's "tol": the scaled KKT error (Waechter & Biegler 2006, eq. 5) at
  // termination.
  double tol = 1e-8;
  // Initial barrier parameter of a cold start (monotone strategy); NaN:
  // Ipopt's default 0.1. Set only for a problem where the default fails.
  double mu_init = std::numeric_limits<double>::quiet_NaN();
  // Ipopt relaxes every bound by bound_relax_factor (default 1e-8, relative)
  // and projects its result back onto the original bounds, which moves an
  // active-bound solution off the KKT point it computed by up to that much.
  // exact_bounds: solve the NLP as given (bound_relax_factor 0).
  bool exact_bounds = false;
  // Ipopt's "acceptable" early exit (15 iterations at acceptable_tol 1e-6,
  // status Solved_To_Acceptable_Level, counted as success); off: only
  // Solve_Succeeded is a success.
  bool acceptable_exit = true;
  int max_iterations = 3000;  // Ipopt's default
  bool print = false;         // Ipopt's iteration log (print_level 5) on stdout
  // Warm starts only (the overload with multipliers): the initial barrier
  // parameter and the pushes of x and the multipliers off their bounds. At a
  // KKT point the central path at mu is O(mu) away, so the start stays there.
  double warm_start_mu = 1e-9;

  // The cross-check's settings: tol 1e-10, so that the unscaled residuals
  // stay below 1e-8 (multipliers and gradients here are O(100)); exact
  // bounds; no acceptable exit. mu_init stays Ipopt's default: a problem
  // that needs another says so itself (ipopt_options_for in solvers.hpp).
  static IpoptOptions crosscheck() {
    IpoptOptions o;
    o.tol = 1e-10;
    o.exact_bounds = true;
    o.acceptable_exit = false;
    return o;
  }
};

template <class Nlp>
struct IpoptOutcome {
  bool success = false;  // Solve_Succeeded, or Solved_To_Acceptable_Level if allowed
  std::string status;    // Ipopt's ApplicationReturnStatus name, e.g. "Solve_Succeeded"
  int iterations = 0;
  int function_evaluations = 0;    // calls that evaluate f and c at a new point
  int derivative_evaluations = 0;  // calls that evaluate grad f and the Jacobian at a new point
  int hessian_evaluations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  typename Nlp::Vector x;        // Ipopt's last iterate (x0 if it never started)
  typename Nlp::ConVector y;     // = Ipopt's lambda
  typename Nlp::Vector y_bound;  // = z_U - z_L
  NlpKkt kkt;                    // at x, y, y_bound; infinite if the NLP cannot be evaluated there
  double solve_time_us = 0.0;    // wall clock of Ipopt's optimisation call
};

namespace detail {

// Runs Ipopt on tnlp with options (ipopt_solver.cpp). Returns the status
// name and whether it is a success under options.
struct IpoptRun {
  bool success;
  std::string status;
  double time_us;
};
IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, const IpoptOptions& options,
                   bool warm_start);

// Ipopt's bound value for "none" (options nlp_lower/upper_bound_inf).
inline constexpr double kIpoptInfinity = 1e19;
inline double to_ipopt_bound(double b) {
  return std::clamp(b, -kIpoptInfinity, kIpoptInfinity);
}

template <class Nlp>
class IpoptAdapter final : public Ipopt::TNLP {
 public:
  static constexpr int kVars = Nlp::kVars, kEq = Nlp::kEq, kIneq = Nlp::kIneq;
  static constexpr int kCons = kEq + kIneq;
  static constexpr int kJacNnz = Nlp::kJacobianNonzeros, kHessNnz = Nlp::kHessianNonzeros;
  using Vector = typename Nlp::Vector;
  using ConVector = typename Nlp::ConVector;

  IpoptAdapter(Nlp& nlp, const Vector& x0, IpoptOutcome<Nlp>& out, const ConVector* y0,
               const Vector* y_bound0)
      : nlp_(nlp), x0_(x0), out_(out), y0_(y0), y_bound0_(y_bound0) {
    Nlp::jacobian_structure(jac_rows_.data(), jac_cols_.data());
    Nlp::hessian_structure(hess_rows_.data(), hess_cols_.data());
    if constexpr (!SparseNlp<Nlp>) {
      jac_ = std::make_unique<typename Nlp::Jacobian>();
      hess_ = std::make_unique<typename Nlp::Hessian>();
    }
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_hess, IndexStyleEnum& style) override {
    n = kVars;
    m = kCons;
    nnz_jac = kJacNnz;
    nnz_hess = kHessNnz;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    Vector xl, xu;
    nlp_.bounds(xl, xu);
    typename Nlp::IneqVector cl, cu;
    nlp_.inequality_bounds(cl, cu);
    for (int j = 0; j < kVars; ++j) {
      x_l[j] = to_ipopt_bound(xl[j]);
      x_u[j] = to_ipopt_bound(xu[j]);
    }
    for (int i = 0; i < kEq; ++i) g_l[i] = g_u[i] = 0.0;
    for (int i = 0; i < kIneq; ++i) {
      g_l[kEq + i] = to_ipopt_bound(cl[i]);
      g_u[kEq + i] = to_ipopt_bound(cu[i]);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) Eigen::Map<Vector>{x} = x0_;
    if ((init_z || init_lambda) && y0_ == nullptr) return false;  // only a warm start asks
    if (init_z) {
      Eigen::Map<Vector>{z_l} = (-*y_bound0_).cwiseMax(0.0);
      Eigen::Map<Vector>{z_u} = y_bound0_->cwiseMax(0.0);
    }
    if (init_lambda) Eigen::Map<ConVector>{lambda} = *y0_;
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    if (!values_at(x)) return false;
    f = f_;
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
              Ipopt::Number* g) override {
    if (!values_at(x)) return false;
    Eigen::Map<ConVector>{g} = c_;
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    if (!derivatives_at(x)) return false;
    Eigen::Map<Vector>{grad} = grad_;
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
      std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
      return true;
    }
    if (!derivatives_at(x)) return false;
    std::copy(jac_values_.begin(), jac_values_.end(), values);
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
      std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
      return true;
    }
    const Vector xv = Eigen::Map<const Vector>(x);
    const ConVector y = Eigen::Map<const ConVector>(lambda);
    ++out_.hessian_evaluations;
    if constexpr (SparseNlp<Nlp>) {
      if (!nlp_.sparse_hessian(xv, obj_factor, y, values)) return false;
    } else {
      if (!nlp_.lagrangian_hessian(xv, obj_factor, y, *hess_)) return false;
      for (int k = 0; k < kHessNnz; ++k) values[k] = (*hess_)(hess_rows_[k], hess_cols_[k]);
    }
    return std::all_of(values, values + kHessNnz, [](double v) { return std::isfinite(v); });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.iterations = iter;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x,
                         const Ipopt::Number* z_l, const Ipopt::Number* z_u, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number objective,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_.x = Eigen::Map<const Vector>(x);
    out_.y = Eigen::Map<const ConVector>(lambda);
    out_.y_bound = Eigen::Map<const Vector>(z_u) - Eigen::Map<const Vector>(z_l);
    out_.objective = objective;
  }

 private:
  // f and c, evaluated once per point (Ipopt asks for them separately).
  bool values_at(const Ipopt::Number* x) {
    const Eigen::Map<const Vector> xv(x);
    if (!values_valid_ || xv != values_x_) {
      values_x_ = xv;
      ++out_.function_evaluations;
      values_ok_ = nlp_.evaluate(values_x_, f_, c_) && std::isfinite(f_) && c_.allFinite();
      values_valid_ = true;
    }
    return values_ok_;
  }
  bool derivatives_at(const Ipopt::Number* x) {
    const Eigen::Map<const Vector> xv(x);
    if (!derivatives_valid_ || xv != derivatives_x_) {
      derivatives_x_ = xv;
      ++out_.derivative_evaluations;
      if constexpr (SparseNlp<Nlp>) {
        derivatives_ok_ = nlp_.sparse_gradients(derivatives_x_, grad_, jac_values_.data());
      } else {
        derivatives_ok_ = nlp_.gradients(derivatives_x_, grad_, *jac_);
        for (int k = 0; k < kJacNnz; ++k) jac_values_[k] = (*jac_)(jac_rows_[k], jac_cols_[k]);
      }
      derivatives_ok_ = derivatives_ok_ && grad_.allFinite() &&
                        std::all_of(jac_values_.begin(), jac_values_.end(), [](double v) { return std::isfinite(v); });
      derivatives_valid_ = true;
    }
    return derivatives_ok_;
  }

  Nlp& nlp_;
  const Vector x0_;
  IpoptOutcome<Nlp>& out_;
  const ConVector* y0_;
  const Vector* y_bound0_;
  std::vector<int> jac_rows_ = std::vector<int>(kJacNnz), jac_cols_ = std::vector<int>(kJacNnz);
  std::vector<int> hess_rows_ = std::vector<int>(kHessNnz), hess_cols_ = std::vector<int>(kHessNnz);
  std::vector<double> jac_values_ = std::vector<double>(kJacNnz);
  bool values_valid_ = false, values_ok_ = false;
  bool derivatives_valid_ = false, derivatives_ok_ = false;
  Vector values_x_, derivatives_x_, grad_;
  double f_ = 0.0;
  ConVector c_;
  std::unique_ptr<typename Nlp::Jacobian> jac_;  // dense NLPs only
  std::unique_ptr<typename Nlp::Hessian> hess_;
};

template <class Nlp>
IpoptOutcome<Nlp> solve(Nlp& nlp, const typename Nlp::Vector& x0,
                        const typename Nlp::ConVector* y0, const typename Nlp::Vector* y_bound0,
                        const IpoptOptions& options);

}  // namespace detail

// Ipopt from x0 (its own multiplier initialisation).
template <class Nlp>
IpoptOutcome<Nlp> solve_with_ipopt(Nlp& nlp, const typename Nlp::Vector& x0,
                                   const IpoptOptions& options = {}) {
  return detail::solve(nlp, x0, nullptr, nullptr, options);
}

// Warm start from a primal-dual point (x0, y0, y_bound0), e.g. the SQP's
// solution: Ipopt starts from these multipliers with barrier parameter
// options.warm_start_mu.
template <class Nlp>
IpoptOutcome<Nlp> solve_with_ipopt(Nlp& nlp, const typename Nlp::Vector& x0,
                                   const typename Nlp::ConVector& y0,
                                   const typename Nlp::Vector& y_bound0,
                                   const IpoptOptions& options = {}) {
  return detail::solve(nlp, x0, &y0, &y_bound0, options);
}

template <class Nlp>
IpoptOutcome<Nlp> detail::solve(Nlp& nlp, const typename Nlp::Vector& x0,
                                const typename Nlp::ConVector* y0,
                                const typename Nlp::Vector* y_bound0,
                                const IpoptOptions& options) {
  IpoptOutcome<Nlp> out;
  out.x = x0;
  out.y.setZero();
  out.y_bound.setZero();
  const Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new IpoptAdapter<Nlp>(nlp, x0, out, y0, y_bound0);
  const IpoptRun run = run_ipopt(tnlp, options, y0 != nullptr);
  out.success = run.success;
  out.status = run.status;
  out.solve_time_us = run.time_us;
  typename Nlp::Vector xl, xu, lagrangian;
  nlp.bounds(xl, xu);
  if (lagrangian_gradient(nlp, out.x, out.y, lagrangian)) {
    for (int j = 0; j < Nlp::kVars; ++j)
      if (xl[j] == xu[j]) out.y_bound[j] = -lagrangian[j];  // fixed: the KKT multiplier (header comment)
  }
  out.kkt = kkt_residuals(nlp, out.x, out.y, out.y_bound);
  return out;
}

}  // namespace sailopt
