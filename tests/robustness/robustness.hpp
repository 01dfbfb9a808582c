// SPDX-License-Identifier: BSD-2-Clause
// The seeded robustness sets: from the paper's tack guesses, the
// controls perturbed by up to +-50% of each bound's half-width and the states
// re-simulated ("consistent"), or the same starts with z0's velocities also
// perturbed by +-30% and not re-simulated ("infeasible start"). A start
// converges when the solver says so AND the independent check on the dense
// NLP (host kkt_residuals) agrees: for the SQP every KKT residual within its
// tolerances, for Ipopt (its own scaled tolerances) the constraint violation
// <= 1e-6.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "ipopt_solver.hpp"
#include "multistart.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt::robustness {

enum class StartKind : unsigned char { kConsistent, kInfeasible };
inline const char* to_string(StartKind k) { return k == StartKind::kConsistent ? "consistent" : "infeasible"; }

inline MultistartOptions set_options(StartKind kind, int starts, std::uint64_t seed) {
  return robustness_options(kind == StartKind::kInfeasible, starts, seed);
}

// The best-known optima (multistart of the SQP and Ipopt): vmg 4.157858 (tack7), 4.345226 (tack10).
template <class Ocp>
constexpr double best_known_vmg() { return Ocp::kN == 7 ? 4.157858 : 4.345226; }

struct SetStats {
  int starts = 0, converged = 0, best = 0;       // best: converged at the best-known optimum (1e-5)
  int wrong_claims = 0;                          // "solved" but failing the independent check
  std::array<int, 8> by_status{};                // indexed by SqpStatus
  long iterations = 0;                           // summed over converged starts
};

// One start by the SQP; true when converged: solved, and the independent
// KKT check on the dense NLP (host kkt_residuals) within the SQP's own
// tolerances (stationarity 1e-8, feasibility and complementarity
// 1e-9). A "solved" that fails the check is a wrong claim, never converged.
template <class Ocp>
bool sqp_converged(Ocp& ocp, OcpSqp<Ocp>& sqp, const typename Ocp::Vector& x0, SetStats& stats,
                   double& vmg_out) {
  const auto& r = sqp.solve(ocp, x0);
  ++stats.by_status[static_cast<int>(r.status)];
  const NlpKkt k = kkt_residuals(ocp, r.x, r.y, r.y_bound);
  const auto& s = sqp.settings();
  const bool verified = k.stationarity <= s.stationarity_tol && k.feasibility <= s.feasibility_tol &&
                        k.complementarity <= s.complementarity_tol;
  if (r.solved() && !verified) ++stats.wrong_claims;
  vmg_out = vmg(ocp, r.x);
  if (r.solved() && verified) stats.iterations += r.iterations;
  return r.solved() && verified;
}

template <class Ocp>
bool ipopt_converged(Ocp& ocp, const typename Ocp::Vector& x0, double& vmg_out) {
  const auto out = solve_with_ipopt(ocp, x0);
  vmg_out = vmg(ocp, out.x);
  return out.success && out.kkt.feasibility <= 1e-6;
}

// Runs a set; `ipopt` counts Ipopt's figures into ipopt_stats too.
template <class Ocp>
SetStats run_set(StartKind kind, int starts, std::uint64_t seed, const SqpSettings& settings = {},
                 SetStats* ipopt_stats = nullptr, void (*on_failure)(int, SqpStatus) = nullptr) {
  Ocp ocp(0.3);
  auto sqp = std::make_unique<OcpSqp<Ocp>>(settings);
  typename Ocp::Vector guess, x0;
  SetStats stats;
  if (!ocp.initial_guess(guess)) return stats;
  const MultistartOptions options = set_options(kind, starts, seed);
  StartGenerator generator(seed);
  for (int i = 0; i < starts; ++i) {
    if (!generator.perturb(ocp, guess, options, x0)) continue;  // never for these sets (counted below)
    ++stats.starts;
    double v = 0.0;
    if (sqp_converged(ocp, *sqp, x0, stats, v)) {
      ++stats.converged;
      if (std::abs(v - best_known_vmg<Ocp>()) <= 1e-5) ++stats.best;
    } else if (on_failure) {
      on_failure(i, sqp->solve(ocp, x0).status);
    }
    if (ipopt_stats) {
      ++ipopt_stats->starts;
      if (ipopt_converged(ocp, x0, v)) {
        ++ipopt_stats->converged;
        if (std::abs(v - best_known_vmg<Ocp>()) <= 1e-5) ++ipopt_stats->best;
      }
    }
  }
  return stats;
}

}  // namespace sailopt::robustness
