// SPDX-License-Identifier: BSD-2-Clause
// The swing-up as one optimal-control problem: from hanging at rest to
// upright within the 1 s horizon, 20 intervals.
#include <cstdio>
#include <memory>

#include "cart_pole.hpp"
#include "sailopt/ocp/solver.hpp"

int main() {
  using Problem = cart_pole::CartPole<20>;
  using Nlp = sailopt::ShootingNlp<Problem>;
  Nlp nlp;
  Nlp::Vector guess;
  if (!nlp.initial_guess(guess)) return 1;
  auto sqp = std::make_unique<sailopt::OcpSqp<Nlp>>();  // large: not on the stack
  const auto& r = sqp->solve(nlp, guess);
  std::printf("%s after %d iterations, objective %.10g\n", sailopt::to_string(r.status), r.iterations, r.objective);
  std::printf("KKT: stationarity %.1e, feasibility %.1e, complementarity %.1e\n", r.kkt.stationarity,
              r.kkt.feasibility, r.kkt.complementarity);
  std::printf("  t s     p m   theta rad     F N\n");
  for (int i = 0; i <= Problem::kN; ++i) {
    const auto x = Nlp::state(r.x, i);
    const double force = i < Problem::kN ? r.x[Nlp::control_index(i, 0)] : 0.0;
    std::printf("%5.2f %7.3f %9.3f %8.2f\n", i * nlp.dt(), x[0], x[1], force);
  }
  return r.solved() ? 0 : 1;
}
