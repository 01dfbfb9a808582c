// SPDX-License-Identifier: BSD-2-Clause
// Multistart for the shooting OCPs (ocp.hpp): the paper's initial guess, then
// seeded random perturbations of its controls, each turned into a consistent
// multiple-shooting guess by forward RK4 simulation from the guess's z0 (as
// appendix A/B build theirs, (58), (64)), each solved by a caller-supplied
// solver; sqp_multistart solves them with sailopt's SQP (the faster solver,
// robust from such starts), each solution checked on the dense NLP,
// with Ipopt as the caller's cross-check of the best. The tack problems have
// many local optima: this is how we look for better ones, not a
// proof that none exists.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "kkt.hpp"
#include "sailopt/models/sailboat/model.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {

struct MultistartOptions {
  int starts = 20;         // perturbed starts, after the unperturbed guess
  std::uint64_t seed = 1;  // std::mt19937_64: the same starts on every platform
  double spread = 1.0;     // perturbation amplitude, fraction of each control's bound half-width
  // After the forward simulation, z0's velocities are scaled by 1 + this * U(-1, 1)
  // and the states are not simulated again: an "infeasible start" (continuity
  // and boundary rows violated). 0: a consistent shooting guess.
  double velocity_spread = 0.0;
  // A solved trial whose step-halving defect exceeds this is spurious: the
  // RK4 map has fixed points far from any solution of the ODE (Ipopt reaches
  // close-hauled "optima" at v_x = 158 and 958 m/s, defects 177 and 703).
  // Every tack optimum found so far has a defect below 0.1.
  double max_halving_defect = 1.0;
};

template <class Ocp>
struct MultistartTrial {
  int start = 0;           // 0: the problem's initial guess; 1..starts: perturbed
  bool simulated = false;  // the forward simulation of the perturbed controls succeeded
  bool solved = false;     // the solver reported a KKT point
  bool spurious = false;   // solved, but halving_defect > max_halving_defect: never the best
  // vmg(ocp, x) and halving_defect of the solution, if solved.
  double vmg = std::numeric_limits<double>::quiet_NaN();
  double halving_defect = std::numeric_limits<double>::quiet_NaN();
  typename Ocp::Vector x0;  // the start
  typename Ocp::Vector x;   // the solver's last point (x0 if the solver never ran)
};

template <class Ocp>
struct MultistartResult {
  std::vector<MultistartTrial<Ocp>> trials;
  int best = -1;  // index of the solved, not spurious trial with the largest vmg; -1: none
};

// z_{i+1} = x_RK4(dt; z_i, q_i) for i = 0..N-1, from x's z0 and controls.
template <class Ocp>
[[nodiscard]] ModelStatus simulate_forward(const Ocp& ocp, typename Ocp::Vector& x) {
  for (int i = 0; i < Ocp::kN; ++i) {
    State<double> z, next;
    Control<double> q;
    for (int k = 0; k < kStateDim; ++k) z[k] = x[Ocp::state_index(i, k)];
    for (int k = 0; k < kControlDim; ++k) q[k] = x[Ocp::control_index(i, k)];
    if (const ModelStatus s = rk4_step(z, q, ocp.dt(), ocp.problem().params, next); s != ModelStatus::kOk) {
      return s;
    }
    for (int k = 0; k < kStateDim; ++k) x[Ocp::state_index(i + 1, k)] = next[k];
  }
  return ModelStatus::kOk;
}

// RK4 step-halving error estimate of a shooting point: the largest
// |x_RK4(dt; z_i, q_i) - x_RK4(dt/2; x_RK4(dt/2; z_i, q_i), q_i)| over the
// intervals and state components, about 15/16 of the full step's local error
// (Hairer, Norsett & Wanner I, II.4). Infinite if the model cannot be evaluated.
template <class Ocp>
double halving_defect(const Ocp& ocp, const typename Ocp::Vector& x) {
  double defect = 0.0;
  for (int i = 0; i < Ocp::kN; ++i) {
    State<double> z, full, mid, half;
    Control<double> q;
    for (int k = 0; k < kStateDim; ++k) z[k] = x[Ocp::state_index(i, k)];
    for (int k = 0; k < kControlDim; ++k) q[k] = x[Ocp::control_index(i, k)];
    const double dt = ocp.dt();
    if (rk4_step(z, q, dt, ocp.problem().params, full) != ModelStatus::kOk ||
        rk4_step(z, q, 0.5 * dt, ocp.problem().params, mid) != ModelStatus::kOk ||
        rk4_step(mid, q, 0.5 * dt, ocp.problem().params, half) != ModelStatus::kOk) {
      return std::numeric_limits<double>::infinity();
    }
    for (int k = 0; k < kStateDim; ++k) defect = std::max(defect, std::abs(full[k] - half[k]));
  }
  return defect;
}

// The seeded start generator: uniform() in [-1, 1) from the top 53 bits of a
// std::mt19937_64, so every platform draws the same starts.
class StartGenerator {
 public:
  explicit StartGenerator(std::uint64_t seed) : rng_(seed) {}
  double uniform() { return 2.0 * static_cast<double>(rng_() >> 11) * 0x1.0p-53 - 1.0; }

  // The guess's controls perturbed by options.spread times each bound's
  // half-width (clamped to the bounds), the states simulated forward from z0,
  // then z0's velocities perturbed by options.velocity_spread (relative) and
  // not simulated again. False if the simulation fails (x is then partial).
  template <class Ocp>
  bool perturb(const Ocp& ocp, const typename Ocp::Vector& guess, const MultistartOptions& options,
               typename Ocp::Vector& x) {
    typename Ocp::Vector lower, upper;
    ocp.bounds(lower, upper);
    x = guess;
    for (int i = 0; i < Ocp::kN; ++i) {
      for (int k = 0; k < kControlDim; ++k) {
        const int j = Ocp::control_index(i, k);
        const double half_width = 0.5 * (upper[j] - lower[j]);
        x[j] = std::clamp(guess[j] + options.spread * half_width * uniform(), lower[j], upper[j]);
      }
    }
    const bool simulated = simulate_forward(ocp, x) == ModelStatus::kOk;
    for (const int k : {kVx, kVy}) {
      const double factor = 1.0 + options.velocity_spread * uniform();  // drawn always: same controls either way
      if (options.velocity_spread > 0.0) x[Ocp::state_index(0, k)] *= factor;
    }
    return simulated;
  }

 private:
  std::mt19937_64 rng_;
};

// The starts of the robustness sets: the paper's controls moved by
// up to +-50% of each bound's half-width, the states re-simulated
// ("consistent"); with infeasible_start, z0's velocities also scaled by
// 1 +- 30% and not re-simulated. The same seed gives both kinds the same
// controls.
inline MultistartOptions robustness_options(bool infeasible_start, int starts, std::uint64_t seed) {
  MultistartOptions o;
  o.starts = starts;
  o.seed = seed;
  o.spread = 0.5;
  o.velocity_spread = infeasible_start ? 0.3 : 0.0;
  return o;
}

// solve(ocp, x0, x) -> bool: solves from x0, writes its point to x, and
// returns true when that point is a KKT point.
template <class Ocp, class Solve>
MultistartResult<Ocp> multistart(Ocp& ocp, Solve&& solve, const MultistartOptions& options = {}) {
  using Vector = typename Ocp::Vector;
  MultistartResult<Ocp> result;
  Vector guess;
  if (!ocp.initial_guess(guess)) return result;
  StartGenerator generator(options.seed);
  for (int start = 0; start <= options.starts; ++start) {
    MultistartTrial<Ocp> trial;
    trial.start = start;
    trial.x0 = guess;
    trial.simulated = start > 0 ? generator.perturb(ocp, guess, options, trial.x0)
                                : simulate_forward(ocp, trial.x0) == ModelStatus::kOk;
    trial.x = trial.x0;
    if (trial.simulated) {
      trial.solved = solve(ocp, static_cast<const Vector&>(trial.x0), trial.x);
      if (trial.solved) {
        trial.vmg = vmg(ocp, trial.x);
        trial.halving_defect = halving_defect(ocp, trial.x);
        trial.spurious = !(trial.halving_defect <= options.max_halving_defect);
      }
    }
    result.trials.push_back(trial);
    const auto& t = result.trials.back();
    if (t.solved && !t.spurious && (result.best < 0 || t.vmg > result.trials[result.best].vmg)) {
      result.best = static_cast<int>(result.trials.size()) - 1;
    }
  }
  return result;
}

// The multistart with sailopt's SQP: a trial is solved when the SQP reports
// a KKT point and the independent check on the dense NLP (kkt.hpp) finds
// every residual within the SQP's tolerances.
// Its settings by default: the SQP's, whose starts in the interior
// (sqp.hpp) reach the best-known tack optima from most perturbed starts
// (the robustness sets).
template <class Ocp>
MultistartResult<Ocp> sqp_multistart(Ocp& ocp, const MultistartOptions& options = {},
                                     const SqpSettings& settings = {}) {
  auto sqp = std::make_unique<OcpSqp<Ocp>>(settings);  // large workspace: not on the stack
  const auto solve = [&sqp, &settings](Ocp& o, const typename Ocp::Vector& x0, typename Ocp::Vector& x) {
    const auto& r = sqp->solve(o, x0);
    x = r.x;
    const NlpKkt k = kkt_residuals(o, r.x, r.y, r.y_bound);
    return r.solved() && k.stationarity <= settings.stationarity_tol &&
           k.feasibility <= settings.feasibility_tol && k.complementarity <= settings.complementarity_tol;
  };
  return multistart(ocp, solve, options);
}

}  // namespace sailopt
