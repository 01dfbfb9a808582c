// SPDX-License-Identifier: BSD-2-Clause
// Ipopt's application object and options: the non-template half of
// ipopt_solver.hpp.
#include "ipopt_solver.hpp"

#include <chrono>
#include <cmath>

namespace sailopt::detail {
namespace {

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

}  // namespace

IpoptRun run_ipopt(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, const IpoptOptions& options,
                   bool warm_start) {
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", options.print ? 5 : 0);
  o.SetNumericValue("tol", options.tol);
  if (!options.acceptable_exit) o.SetIntegerValue("acceptable_iter", 0);
  o.SetIntegerValue("max_iter", options.max_iterations);
  o.SetStringValue("hessian_approximation", "exact");
  o.SetNumericValue("nlp_lower_bound_inf", -kIpoptInfinity);
  o.SetNumericValue("nlp_upper_bound_inf", kIpoptInfinity);
  if (options.exact_bounds) o.SetNumericValue("bound_relax_factor", 0.0);
  if (!warm_start) {
    if (!std::isnan(options.mu_init)) o.SetNumericValue("mu_init", options.mu_init);
  } else {
    const double mu = options.warm_start_mu;
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("mu_init", mu);
    o.SetNumericValue("warm_start_bound_push", mu);
    o.SetNumericValue("warm_start_bound_frac", mu);
    o.SetNumericValue("warm_start_slack_bound_push", mu);
    o.SetNumericValue("warm_start_slack_bound_frac", mu);
    o.SetNumericValue("warm_start_mult_bound_push", mu);
  }
  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // "": no ipopt.opt file
  double time_us = 0.0;
  if (status == Ipopt::Solve_Succeeded) {
    const auto start = std::chrono::steady_clock::now();
    status = app->OptimizeTNLP(tnlp);
    time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
                  .count();
  }
  const bool success = status == Ipopt::Solve_Succeeded ||
                       (options.acceptable_exit && status == Ipopt::Solved_To_Acceptable_Level);
  return {success, status_name(status), time_us};
}

}  // namespace sailopt::detail
