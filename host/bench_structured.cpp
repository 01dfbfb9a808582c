// SPDX-License-Identifier: BSD-2-Clause
// Host time per SQP iteration on the cart-pole (examples/cart_pole)
// at N = 20 .. 320, the condensed path (dense active-set QP) beside the
// structured one (Riccati interior point), in one run; and each solver's
// sizeof. A benchmark: it prints figures, it asserts nothing.
//   cmake --build build/host --target bench_structured && build/host/host/bench_structured
#include <chrono>
#include <cstdio>
#include <memory>

#include "cart_pole/cart_pole.hpp"
#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/structured_subproblem.hpp"

using namespace sailopt;

namespace {

struct Timing {
  const char* status;
  int iterations;
  double objective, us_per_iteration;
};

// The median-free figure: total time of `reps` solves from the guess over
// their SQP iterations (the solves are identical, so this is a mean).
template <class Solver, class Nlp>
Timing time_solve(Solver& sqp, Nlp& nlp, const typename Nlp::Vector& x0, int reps) {
  const auto start = std::chrono::steady_clock::now();
  int iterations = 0;
  const typename Solver::Result* r = nullptr;
  for (int k = 0; k < reps; ++k) {
    r = &sqp.solve(nlp, x0);
    iterations += r->iterations;
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (r->status == SqpStatus::kQpFailure) std::printf("  (qp status %s)\n", to_string(r->qp_status));
  return {to_string(r->status), r->iterations, r->objective, us / (iterations > 0 ? iterations : 1)};
}

template <int kN>
void row(int reps) {
  using Nlp = ShootingNlp<cart_pole::CartPole<kN>>;
  using Dense = Sqp<Nlp, CondensedSubproblem<Nlp>>;
  using Structured = Sqp<Nlp, StructuredSubproblem<Nlp>>;
  auto nlp = std::make_unique<Nlp>();
  typename Nlp::Vector x0;
  if (!nlp->initial_guess(x0)) return;
  auto dense = std::make_unique<Dense>();
  auto structured = std::make_unique<Structured>();
  const Timing d = time_solve(*dense, *nlp, x0, reps);
  const Timing s = time_solve(*structured, *nlp, x0, reps);
  std::printf("%4d | %9zu %9zu | %-8s %3d %12.6f %10.1f | %-8s %3d %12.6f %10.1f | %6.3f\n", kN, sizeof(Dense),
              sizeof(Structured), d.status, d.iterations, d.objective, d.us_per_iteration, s.status, s.iterations,
              s.objective, s.us_per_iteration, s.us_per_iteration / d.us_per_iteration);
}

}  // namespace

int main() {
  std::printf("cart-pole swing-up from rest, 1 s horizon; host time per SQP iteration (us)\n");
  std::printf("   N | sizeof(Sqp) dense structured | dense: status it objective us/it | "
              "structured: status it objective us/it | ratio\n");
  row<20>(20);
  row<40>(10);
  row<80>(4);
  row<160>(2);
  row<320>(1);
  return 0;
}
