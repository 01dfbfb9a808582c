// The paper's three problems with the figures it reports (sections IV-D,
// V-D), and the solver sailopt uses for them.
#pragma once

#include "sailopt/models/sailboat/condensed.hpp"
#include "sailopt/models/sailboat/ocp.hpp"
#include "sailopt/core/sqp.hpp"

namespace sailopt {

struct Scenario {
  const char* name;
  int intervals;
  double dt;          // s, (36) and (50)
  double paper_vmg;   // m/s: (37) v_x; (51), (52) p_x,N / (N dt)
  int paper_iterations;  // fmincon SQP iterations the paper reports
};

inline constexpr Scenario kCloseHauledScenario{"close-hauled", 1, 0.1, 4.6432, 18};
inline constexpr Scenario kTack7Scenario{"tack7", 7, 0.3, 4.2553, 49};
inline constexpr Scenario kTack10Scenario{"tack10", 10, 0.3, 4.4115, 64};

// The SQP on the condensed QP, for one of the shooting OCPs.
template <class Ocp>
using OcpSqp = Sqp<Ocp, CondensedSubproblem<Ocp>>;

// Calls visit.template operator()<Ocp>(scenario) for each problem, in order.
template <class Visitor>
void for_each_scenario(Visitor&& visit) {
  visit.template operator()<CloseHauled>(kCloseHauledScenario);
  visit.template operator()<Tack7>(kTack7Scenario);
  visit.template operator()<Tack10>(kTack10Scenario);
}

}  // namespace sailopt
