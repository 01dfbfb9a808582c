// SPDX-License-Identifier: BSD-2-Clause
// A unicycle drives from rest at the origin to rest at (5, 0) m, around a
// round obstacle, within a lane (unicycle.hpp), with least effort.
#include <cmath>
#include <cstdio>
#include <memory>

#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "unicycle.hpp"

int main() {
  using Problem = unicycle::Problem;
  using Nlp = sailopt::ShootingNlp<Problem>;
  Nlp nlp;
  Nlp::Vector x0;
  if (!nlp.initial_guess(x0)) return 1;
  auto sqp = std::make_unique<sailopt::Sqp<Nlp, sailopt::CondensedSubproblem<Nlp>>>();  // large: not on the stack
  const auto& r = sqp->solve(nlp, x0);
  double clearance = 1e300;  // the smallest distance to the obstacle's edge over the nodes
  for (int i = 0; i < Problem::kN; ++i) {
    const double dx = r.x[Nlp::state_index(i, 0)] - Problem::kObstacleX;
    const double dy = r.x[Nlp::state_index(i, 1)] - Problem::kObstacleY;
    clearance = std::fmin(clearance, std::hypot(dx, dy) - Problem::kRadius);
  }
  std::printf("%s after %d iterations\nobjective = %.12g\n", sailopt::to_string(r.status), r.iterations,
              r.objective);
  std::printf("final position = (%.4f, %.4f) m\nclearance = %.2e m\n", r.x[Nlp::state_index(Problem::kN, 0)],
              r.x[Nlp::state_index(Problem::kN, 1)], clearance);
  return r.solved() ? 0 : 1;
}
