// SPDX-License-Identifier: BSD-2-Clause
// Must not compile: a problem type without its Status enum (and with a
// dynamics that only takes double) is not an OcpProblem, and ShootingNlp
// says which member is missing. Built only by the test
// ocp_concept_rejects_a_bad_problem, which expects the message.
#include <array>

#include "sailopt/ocp/shooting_nlp.hpp"

struct NotAProblem {
  static constexpr int kNx = 1, kNu = 1, kNp = 0, kN = 5, kNg = 0, kNc = 0, kSubsteps = 1;
  static constexpr sailopt::InitialState kInitialState = sailopt::InitialState::kFixed;
  static constexpr sailopt::Integrator kIntegrator = sailopt::Integrator::kRk4;
  static constexpr std::array<bool, 2> kSeeded = {true, true};
  static constexpr std::array<bool, 1> kBoundedStates = {false};
  static constexpr std::array<sailopt::CouplingTerm, 0> kCoupling{};
  bool dynamics(const sailopt::Stage<0>&, const std::array<double, 1>& x, const std::array<double, 1>& u,
                std::array<double, 1>& xdot) const {
    xdot[0] = x[0] + u[0];
    return true;
  }
};

sailopt::ShootingNlp<NotAProblem> nlp;
