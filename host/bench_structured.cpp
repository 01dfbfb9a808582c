// SPDX-License-Identifier: BSD-2-Clause
// Host time per SQP iteration on the cart-pole (examples/cart_pole)
// at N = 20 .. 320, the condensed path (dense active-set QP) beside the
// structured one (Riccati interior point), in one run; each solver's
// sizeof (at N = 80 also the structured controller's, in double and
// float); each path's growth from N = 80 to N = 320, per SQP iteration and,
// on the structured path, per interior-point iteration (the QP iterations
// per SQP iteration vary with N), and of the interior point alone on one
// QP. A benchmark: it prints figures, it asserts nothing.
//   cmake --build build/host --target bench_structured && build/host/host/bench_structured
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>

#include "cart_pole/cart_pole.hpp"
#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/structured_subproblem.hpp"

using namespace sailopt;

namespace {

struct Timing {
  const char* status = "";
  int iterations = 0, qp_iterations = 0;
  double objective = 0.0, us_per_iteration = std::numeric_limits<double>::infinity();
  double us_per_qp_iteration = std::numeric_limits<double>::infinity();
};

// One solve from the guess; the fastest of the repetitions is kept (the
// solves are identical, so the others differ only by the host's load).
template <class Solver, class Nlp>
void time_solve(Solver& sqp, Nlp& nlp, const typename Nlp::Vector& x0, Timing& t) {
  const auto start = std::chrono::steady_clock::now();
  const auto& r = sqp.solve(nlp, x0);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  if (r.status == SqpStatus::kQpFailure) std::printf("  (qp status %s)\n", to_string(r.qp_status));
  t = {to_string(r.status), r.iterations, r.qp_iterations, r.objective,
       std::min(t.us_per_iteration, us / std::max(r.iterations, 1)),
       std::min(t.us_per_qp_iteration, us / std::max(r.qp_iterations, 1))};
}

struct Row {
  Timing dense, structured;
};

// The two paths alternate, so that both see the same load.
template <int kN>
Row row(int reps) {
  using Nlp = ShootingNlp<cart_pole::CartPole<kN>>;
  using Dense = Sqp<Nlp, CondensedSubproblem<Nlp>>;
  using Structured = Sqp<Nlp, StructuredSubproblem<Nlp>>;
  auto nlp = std::make_unique<Nlp>();
  typename Nlp::Vector x0;
  Row r;
  if (!nlp->initial_guess(x0)) return r;
  auto dense = std::make_unique<Dense>();
  auto structured = std::make_unique<Structured>();
  for (int k = 0; k < reps; ++k) {
    time_solve(*dense, *nlp, x0, r.dense);
    time_solve(*structured, *nlp, x0, r.structured);
  }
  const Timing& d = r.dense;
  const Timing& s = r.structured;
  std::printf("%4d | %9zu %9zu | %-8s %3d %12.6f %10.1f | %-8s %3d %12.6f %10.1f %5d %8.2f | %6.3f\n", kN,
              sizeof(Dense), sizeof(Structured), d.status, d.iterations, d.objective, d.us_per_iteration, s.status,
              s.iterations, s.objective, s.us_per_iteration, s.qp_iterations, s.us_per_qp_iteration,
              s.us_per_iteration / d.us_per_iteration);
  return r;
}

// The interior point alone, per iteration, on one QP: the real-time
// iteration's at the guess (its blocks convexified as the controller's
// preparation does); the fastest of the repetitions.
template <int kN>
double interior_point_alone() {
  using Nlp = ShootingNlp<cart_pole::CartPole<kN>>;
  using Sub = StructuredSubproblem<Nlp>;
  auto nlp = std::make_unique<Nlp>();
  auto sub = std::make_unique<Sub>();
  auto qp = std::make_unique<typename Sub::QpData>();
  auto ipm = std::make_unique<typename Sub::Qp>();
  typename Nlp::Vector x, xl, xu;
  typename Nlp::ConVector c;
  double f;
  nlp->bounds(xl, xu);
  if (!nlp->initial_guess(x) || !nlp->evaluate(x, f, c) ||
      !sub->linearise(*nlp, x, Nlp::ConVector::Zero(), HessianMode::kExact) || !sub->convexify_blocks(1e-3, 1e-6))
    return 0.0;
  sub->assemble(*nlp, x, c, xl, xu, 0.0, *qp);
  QpSettings settings;
  settings.definite_only = true;
  double best = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (int k = 0; k < 20; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const auto& out = ipm->solve(*qp, settings);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    iterations = out.iterations;
    best = std::min(best, us / std::max(out.iterations, 1));
  }
  std::printf("%4d | %3d iterations, %8.2f us per iteration, %6.3f us per iteration and stage\n", kN, iterations,
              best, best / kN);
  return best;
}

// The structured controller's memory at N = 80 in Scalar.
template <class Scalar>
void print_sizes() {
  using P80 = cart_pole::CartPole<80, Scalar>;
  using Sub80 = StructuredSubproblem<ShootingNlp<P80>>;
  std::printf("  N = 80 structured, %s: sizeof(Controller) %zu, sizeof(QpData) %zu, sizeof(RiccatiQp) %zu (its stack frame)\n",
              sizeof(Scalar) == 4 ? "float" : "double", sizeof(Controller<P80, ControllerMode::kSqp, Sub80>),
              sizeof(typename Sub80::QpData), sizeof(typename Sub80::Qp));
}

}  // namespace

int main() {
  std::printf("cart-pole swing-up from rest, 1 s horizon; host time per SQP iteration (us, the fastest of the runs)\n");
  std::printf("   N | sizeof(Sqp) dense structured | dense: status it objective us/it | "
              "structured: status it objective us/it ipm-it us/ipm-it | ratio\n");
  row<20>(20);
  row<40>(10);
  const Row r80 = row<80>(6);
  print_sizes<double>();
  print_sizes<float>();
  row<160>(3);
  const Row r320 = row<320>(2);
  std::printf("growth N = 80 -> 320 per iteration: dense %.1fx, structured %.1fx (per interior-point iteration %.1fx)\n",
              r320.dense.us_per_iteration / r80.dense.us_per_iteration,
              r320.structured.us_per_iteration / r80.structured.us_per_iteration,
              r320.structured.us_per_qp_iteration / r80.structured.us_per_qp_iteration);
  std::printf("the interior point alone on one QP (the real-time iteration's at the guess)\n");
  interior_point_alone<20>();
  const double i80 = interior_point_alone<80>();
  const double i320 = interior_point_alone<320>();
  std::printf("growth N = 80 -> 320 per interior-point iteration on one QP: %.2fx\n", i320 / i80);
  return 0;
}
