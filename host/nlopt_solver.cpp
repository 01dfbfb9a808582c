// SPDX-License-Identifier: BSD-2-Clause
// NLopt's optimiser object and options: the non-template half of
// nlopt_solver.hpp.
#include "nlopt_solver.hpp"

#include <chrono>
#include <limits>
#include <vector>

namespace sailopt::detail {

void stop_slsqp(void* opt) {
  if (opt != nullptr) nlopt_force_stop(static_cast<nlopt_opt>(opt));
}

std::string nlopt_status_name(int result) {
  return nlopt_result_to_string(static_cast<nlopt_result>(result));
}

bool nlopt_converged(int result) {
  return result == NLOPT_SUCCESS || result == NLOPT_FTOL_REACHED || result == NLOPT_XTOL_REACHED;
}

NloptRun run_slsqp(NloptProblem& p, const NloptOptions& options) {
  const nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(p.n));
  if (opt == nullptr) return {NLOPT_OUT_OF_MEMORY, std::numeric_limits<double>::quiet_NaN(), 0.0};
  *p.opt_slot = opt;  // the callbacks' context, for nlopt_force_stop
  nlopt_set_min_objective(opt, p.objective, p.data);
  nlopt_set_lower_bounds(opt, p.lower.data());
  nlopt_set_upper_bounds(opt, p.upper.data());
  const std::vector<double> eq_tol(p.equalities, options.constraint_tol);
  const std::vector<double> ineq_tol(p.inequalities, options.constraint_tol);
  if (p.equalities > 0) {
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(p.equalities), p.equality, p.data, eq_tol.data());
  }
  if (p.inequalities > 0) {
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(p.inequalities), p.inequality, p.data,
                                     ineq_tol.data());
  }
  nlopt_set_ftol_rel(opt, options.ftol_rel);
  nlopt_set_xtol_rel(opt, options.xtol_rel);
  nlopt_set_maxeval(opt, options.max_evaluations);
  double f = std::numeric_limits<double>::quiet_NaN();
  const auto start = std::chrono::steady_clock::now();
  const nlopt_result result = nlopt_optimize(opt, p.x.data(), &f);
  const double time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  nlopt_destroy(opt);
  *p.opt_slot = nullptr;
  return {result, f, time_us};
}

}  // namespace sailopt::detail
