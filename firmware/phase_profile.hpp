// SPDX-License-Identifier: BSD-2-Clause
// Instructions per phase of an SQP solve, on the target (build option
// SAILOPT_PHASE_PROFILE: the image sailopt_profile_fw). The SQP is left as
// it is: the profile wraps the three types the SQP is built from, so each
// phase is one call the SQP already makes.
//   derivatives  Subproblem::linearise (the AD of every stage and of l_N)
//   condensing   Subproblem::assemble
//   qp           QpSolver::solve, every attempt (the non-convex ones too)
//   line_search  Nlp::evaluate (trial points, second-order corrections, the start)
//   rest         the solve's total minus those: the SQP's QP preparation
//                (scaling, convexification), multiplier recovery, merit and
//                KKT bookkeeping, the initial guess
// Each counter read costs a few dozen instructions, charged to its phase;
// the image without the option has none of this.
// Within the QP and the condensing, the probe points of core/probe.hpp
// (BoardProbe) count the steps of each, exclusively: a step nested in another
// (a push inside the warm start) is charged to itself, not to both, and the
// probe's own counter reads are charged to neither.
#pragma once

#include <array>
#include <cstdint>

#include "board.hpp"
#include "sailopt/core/qp.hpp"
#include "sailopt/ocp/condensing.hpp"

namespace profile {

enum class Phase : unsigned char { kDerivatives, kCondensing, kQp, kLineSearch, kCount };
inline constexpr int kPhases = static_cast<int>(Phase::kCount);
inline constexpr std::array<const char*, kPhases> kPhaseNames = {"derivatives", "condensing", "qp", "line_search"};

struct Counts {
  std::array<std::uint64_t, kPhases> instructions{};
  int qp_calls = 0;
  int qp_non_convex = 0;                    // attempts the SQP convexifies and repeats
  std::uint64_t qp_non_convex_instructions = 0;  // their share of the qp phase
};
inline Counts counts;  // of the current solve; reset() before it

// Instructions and entries per probe point (exclusive, see above).
struct StepCounts {
  std::array<std::uint64_t, sailopt::kProbePoints> instructions{};
  std::array<std::uint32_t, sailopt::kProbePoints> calls{};
};
inline StepCounts steps;
inline constexpr std::array<const char*, sailopt::kProbePoints> kStepNames = {
    "qp_checks", "qp_cholesky", "qp_form_j", "qp_equalities", "qp_warm_start", "qp_push", "qp_drop",
    "qp_kkt_solve", "qp_dual_loop", "qp_refine", "qp_certify", "cond_sensitivity", "cond_curvature", "cond_rows"};

inline void reset() {
  counts = Counts{};
  steps = StepCounts{};
}

// The probe of the QP and the condensing: a stack of open steps; the
// instructions between two events go to the innermost open step.
struct BoardProbe {
  class Scope {
   public:
    explicit Scope(sailopt::ProbePoint point) {
      charge();
      open_[depth_++] = point;
      ++steps.calls[static_cast<int>(point)];
      mark_ = board::instruction_counter_read();
    }
    ~Scope() {
      charge();
      --depth_;
      mark_ = board::instruction_counter_read();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    static void charge() {
      if (depth_ > 0)
        steps.instructions[static_cast<int>(open_[depth_ - 1])] += board::instruction_counter_read() - mark_;
    }
    static inline std::array<sailopt::ProbePoint, 16> open_{};  // deepest nesting is 4
    static inline int depth_ = 0;
    static inline std::uint64_t mark_ = 0;
  };
};

// Charges the instructions between construction and destruction to a phase.
class Scope {
 public:
  explicit Scope(Phase phase) : phase_(phase), start_(board::instruction_counter_read()) {}
  ~Scope() { counts.instructions[static_cast<int>(phase_)] += board::instruction_counter_read() - start_; }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  Phase phase_;
  std::uint64_t start_;
};

template <class Nlp>
class ProfiledNlp : public Nlp {
 public:
  using Nlp::Nlp;
  [[nodiscard]] bool evaluate(const typename Nlp::Vector& x, double& objective, typename Nlp::ConVector& c) {
    const Scope scope(Phase::kLineSearch);
    return Nlp::evaluate(x, objective, c);
  }
};

template <class Qp>
class ProfiledQp : public Qp {
 public:
  template <class Settings>
  [[nodiscard]] const typename Qp::Result& solve(const typename Qp::Problem& qp, const Settings& settings,
                                                 const typename Qp::WorkingSet* warm_start) {
    const Scope scope(Phase::kQp);
    const std::uint64_t start = board::instruction_counter_read();
    const auto& out = Qp::solve(qp, settings, warm_start);
    ++counts.qp_calls;
    if (out.status == sailopt::QpStatus::kNonConvex || out.status == sailopt::QpStatus::kUnbounded) {
      ++counts.qp_non_convex;
      counts.qp_non_convex_instructions += board::instruction_counter_read() - start;
    }
    return out;
  }
};

template <class Nlp>
class ProfiledSubproblem : public sailopt::CondensedSubproblem<Nlp, BoardProbe> {
  using Base = sailopt::CondensedSubproblem<Nlp, BoardProbe>;

 public:
  using Qp = ProfiledQp<typename Base::Qp>;
  [[nodiscard]] bool linearise(Nlp& nlp, const typename Base::Vector& x, const typename Base::ConVector& y,
                               sailopt::HessianMode mode) {
    const Scope scope(Phase::kDerivatives);
    return Base::linearise(nlp, x, y, mode);
  }
  void assemble(const Nlp& nlp, const typename Base::Vector& x, const typename Base::ConVector& c,
                const typename Base::Vector& xl, const typename Base::Vector& xu, double elastic_weight,
                typename Base::QpData& qp) const {
    const Scope scope(Phase::kCondensing);
    Base::assemble(nlp, x, c, xl, xu, elastic_weight, qp);
  }
};

}  // namespace profile
