// Ipopt on any dense NLP of lib/include/sailopt/nlp.hpp: the same function
// values and the same exact first and second derivatives the SQP uses, so a
// difference between the two solvers is a difference of algorithm only.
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
#include <cmath>
#include <limits>
#include <string>

namespace sailopt {

struct IpoptOptions {
  // Ipopt's "tol": the scaled KKT error (Waechter & Biegler 2006, eq. 5) at
  // termination. Ipopt's "acceptable" early exit is switched off, so a run
  // reports Solve_Succeeded only at this tolerance.
  double tol = 1e-10;
  int max_iterations = 3000;
  bool print = false;  // Ipopt's iteration log (print_level 5) on stdout
  // Initial barrier parameter of a cold start (monotone strategy). Ipopt's
  // default 0.1 pulls a good guess far into the interior: from appendix B it
  // diverges on tack10 (Restoration_Failed). 1e-2 (also 2e-2, 5e-2) solves
  // every problem here; the adaptive strategy solves the tacks but takes
  // close-hauled to another KKT point (v_x = -0.21 m/s).
  double mu_init = 1e-2;
  // Warm starts only (the overload with multipliers): the initial barrier
  // parameter and the pushes of x and the multipliers off their bounds. At a
  // KKT point the central path at mu is O(mu) away, so the start stays there.
  double warm_start_mu = 1e-9;
};

// KKT residuals of the NLP at a point, infinity norms, unscaled, with the
// definitions of the SQP: stationarity |grad f + J'y + y_bound|, feasibility
// the largest equality, inequality or bound violation, complementarity the
// largest |multiplier| * slack of its (inequality or bound) side.
struct NlpKkt {
  double stationarity = std::numeric_limits<double>::infinity();
  double feasibility = std::numeric_limits<double>::infinity();
  double complementarity = std::numeric_limits<double>::infinity();
};

template <class Nlp>
struct IpoptOutcome {
  bool success = false;  // Ipopt's Solve_Succeeded
  std::string status;    // Ipopt's ApplicationReturnStatus name, e.g. "Solve_Succeeded"
  int iterations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();
  typename Nlp::Vector x;        // Ipopt's last iterate (x0 if it never started)
  typename Nlp::ConVector y;     // = Ipopt's lambda
  typename Nlp::Vector y_bound;  // = z_U - z_L
  NlpKkt kkt;                    // at x, y, y_bound; infinite if the NLP cannot be evaluated there
  double solve_time_us = 0.0;    // wall clock of Ipopt's optimisation call
};

namespace detail {

// Runs Ipopt on tnlp with options (ipopt_solver.cpp). Returns the status
// name; success is Solve_Succeeded.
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

// Dense Jacobian (row-major) and dense lower-triangular Hessian structure:
// the structural zeros of a problem are its own business, and the values
// passed are exactly the NLP's dense matrices.
template <class Nlp>
class IpoptAdapter final : public Ipopt::TNLP {
 public:
  static constexpr int kVars = Nlp::kVars, kEq = Nlp::kEq, kIneq = Nlp::kIneq;
  static constexpr int kCons = kEq + kIneq;
  static constexpr int kJacobianEntries = kCons * kVars;
  static constexpr int kHessianEntries = kVars * (kVars + 1) / 2;
  using Vector = typename Nlp::Vector;
  using ConVector = typename Nlp::ConVector;

  IpoptAdapter(Nlp& nlp, const Vector& x0, IpoptOutcome<Nlp>& out, const ConVector* y0,
               const Vector* y_bound0)
      : nlp_(nlp), x0_(x0), out_(out), y0_(y0), y_bound0_(y_bound0) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_hess, IndexStyleEnum& style) override {
    n = kVars;
    m = kCons;
    nnz_jac = kJacobianEntries;
    nnz_hess = kHessianEntries;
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
      for (int i = 0, k = 0; i < kCons; ++i) {
        for (int j = 0; j < kVars; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      }
      return true;
    }
    if (!derivatives_at(x)) return false;
    for (int i = 0, k = 0; i < kCons; ++i) {
      for (int j = 0; j < kVars; ++j, ++k) values[k] = jac_(i, j);
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (int i = 0, k = 0; i < kVars; ++i) {
        for (int j = 0; j <= i; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      }
      return true;
    }
    const Vector xv = Eigen::Map<const Vector>(x);
    const ConVector y = Eigen::Map<const ConVector>(lambda);
    if (!nlp_.lagrangian_hessian(xv, obj_factor, y, hess_) || !hess_.allFinite()) return false;
    for (int i = 0, k = 0; i < kVars; ++i) {
      for (int j = 0; j <= i; ++j, ++k) values[k] = hess_(i, j);
    }
    return true;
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
      values_ok_ = nlp_.evaluate(values_x_, f_, c_) && std::isfinite(f_) && c_.allFinite();
      values_valid_ = true;
    }
    return values_ok_;
  }
  bool derivatives_at(const Ipopt::Number* x) {
    const Eigen::Map<const Vector> xv(x);
    if (!derivatives_valid_ || xv != derivatives_x_) {
      derivatives_x_ = xv;
      derivatives_ok_ =
          nlp_.gradients(derivatives_x_, grad_, jac_) && grad_.allFinite() && jac_.allFinite();
      derivatives_valid_ = true;
    }
    return derivatives_ok_;
  }

  Nlp& nlp_;
  const Vector x0_;
  IpoptOutcome<Nlp>& out_;
  const ConVector* y0_;
  const Vector* y_bound0_;
  bool values_valid_ = false, values_ok_ = false;
  bool derivatives_valid_ = false, derivatives_ok_ = false;
  Vector values_x_, derivatives_x_, grad_;
  double f_ = 0.0;
  ConVector c_;
  typename Nlp::Jacobian jac_;
  typename Nlp::Hessian hess_;
};

template <class Nlp>
IpoptOutcome<Nlp> solve(Nlp& nlp, const typename Nlp::Vector& x0,
                        const typename Nlp::ConVector* y0, const typename Nlp::Vector* y_bound0,
                        const IpoptOptions& options);

}  // namespace detail

template <class Nlp>
NlpKkt kkt_residuals(Nlp& nlp, const typename Nlp::Vector& x, const typename Nlp::ConVector& y,
                     const typename Nlp::Vector& y_bound) {
  NlpKkt k;
  double f;
  typename Nlp::ConVector c;
  typename Nlp::Vector grad;
  typename Nlp::Jacobian jac;
  if (!nlp.evaluate(x, f, c) || !nlp.gradients(x, grad, jac)) return k;
  typename Nlp::Vector xl, xu;
  nlp.bounds(xl, xu);
  typename Nlp::IneqVector cl, cu;
  nlp.inequality_bounds(cl, cu);
  k.stationarity = (grad + jac.transpose() * y + y_bound).template lpNorm<Eigen::Infinity>();
  k.feasibility = 0.0;
  k.complementarity = 0.0;
  for (int i = 0; i < Nlp::kEq; ++i) k.feasibility = std::max(k.feasibility, std::abs(c[i]));
  // y_i <= 0 belongs to the lower side, y_i >= 0 to the upper (nlp.hpp).
  const auto side = [&k](double value, double lower, double upper, double multiplier) {
    k.feasibility = std::max({k.feasibility, lower - value, value - upper});
    if (multiplier == 0.0) return;
    const double slack = multiplier < 0 ? value - lower : upper - value;
    k.complementarity = std::max(k.complementarity, std::abs(multiplier) * std::max(slack, 0.0));
  };
  for (int i = 0; i < Nlp::kIneq; ++i) side(c[Nlp::kEq + i], cl[i], cu[i], y[Nlp::kEq + i]);
  for (int j = 0; j < Nlp::kVars; ++j) side(x[j], xl[j], xu[j], y_bound[j]);
  return k;
}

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
  out.kkt = kkt_residuals(nlp, out.x, out.y, out.y_bound);
  return out;
}

}  // namespace sailopt
