// SPDX-License-Identifier: BSD-2-Clause
// A unicycle drives from rest at the origin to rest at (5, 0) m, around a
// round obstacle, within a lane (unicycle.hpp), with least effort.
#include <cmath>
#include <cstdio>
#include <memory>

#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/stage.hpp"
#include "unicycle.hpp"

// The smallest distance to the obstacle's edge between the nodes: the
// plant (the same dynamics, 64 steps per interval) driven by each
// interval's control from the planned node. Constraints hold at the nodes
// only; this is what the path cuts in between.
template <class Nlp>
double clearance_between_nodes(const Nlp& nlp, const typename Nlp::Vector& x) {
  using Problem = typename Nlp::Problem;
  constexpr int kFine = 64;
  double clearance = 1e300;
  for (int i = 0; i < Problem::kN; ++i) {
    sailopt::Values<double, Problem::kNx> xs, next;
    sailopt::Values<double, Problem::kNu> us;
    for (int k = 0; k < Problem::kNx; ++k) xs[k] = x[Nlp::state_index(i, k)];
    for (int k = 0; k < Problem::kNu; ++k) us[k] = x[Nlp::control_index(i, k)];
    const sailopt::Stage<Problem::kNp> fine{i, nlp.dt() / kFine, nlp.data().parameters};
    for (int m = 0; m < kFine; ++m) {
      if (sailopt::step(nlp.problem(), fine, xs, us, next) != Problem::Status::kOk) return -1e300;
      xs = next;
      const double dx = xs[0] - Problem::kObstacleX, dy = xs[1] - Problem::kObstacleY;
      clearance = std::fmin(clearance, std::hypot(dx, dy) - Problem::kRadius);
    }
  }
  return clearance;
}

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
  std::printf("clearance between nodes = %.2e m\n", clearance_between_nodes(nlp, r.x));
  return r.solved() ? 0 : 1;
}
