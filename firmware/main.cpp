// PROVISIONAL firmware main: the reporting and measurement are final, the
// workload is a stand-in until lib/ provides the solver API. Swap: replace
// solve_quadratic<> and the scenario list with the sailopt solves, fill the
// remaining contract keys (N, dt, solver, vmg, kkt) in report().
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>
#include <string_view>

#include "board.hpp"
#include "json_line.hpp"

namespace {

struct Outcome {
  const char* status;  // "solved" or a failure name
  int iterations;
  double objective;
};

// Stand-in workload: minimise 0.5 x'Ax - b'x for a fixed symmetric, strictly
// diagonally dominant (so positive definite) A: a fixed-size Cholesky
// factorisation, then iterative refinement until the residual is negligible.
template <int kN>
[[gnu::noinline]] Outcome solve_quadratic() {
  using Matrix = Eigen::Matrix<double, kN, kN>;
  using Vector = Eigen::Matrix<double, kN, 1>;
  constexpr int kMaxRefinements = 5;
  const Matrix a = Matrix::NullaryExpr([](Eigen::Index i, Eigen::Index j) {
    return i == j ? double{kN} : static_cast<double>((i * j + i + j) % 11) / 11.0 - 0.5;
  });
  const Vector b = Vector::LinSpaced(-1.0, 1.0);
  const Eigen::LLT<Matrix> llt(a);
  if (llt.info() != Eigen::Success) {
    return {"factorization_failed", 0, std::numeric_limits<double>::quiet_NaN()};
  }
  Vector x = llt.solve(b);
  for (int iteration = 1; iteration <= kMaxRefinements; ++iteration) {
    const Vector residual = b - a * x;
    if (residual.template lpNorm<Eigen::Infinity>() <= 1e-15 * b.template lpNorm<Eigen::Infinity>()) {
      return {"solved", iteration, 0.5 * x.dot(a * x) - b.dot(x)};
    }
    x += llt.solve(residual);
  }
  return {"iteration_limit", kMaxRefinements, 0.5 * x.dot(a * x) - b.dot(x)};
}

// Runs one scenario, measured from a freshly painted stack, and prints its
// line. `solve` must not be inlined ([[gnu::noinline]]), so that all of its
// work stays inside the call that the counter reads bracket.
bool report(const char* scenario, Outcome (*solve)()) {
  board::stack_paint();
  board::instruction_counter_start();
  const Outcome outcome = solve();
  const std::uint64_t instructions = board::instruction_counter_read();
  const std::size_t stack_peak = board::stack_peak_bytes();

  JsonLine line;
  line.text("scenario", scenario)
      .text("status", outcome.status)
      .integer("iterations", outcome.iterations)
      .number("objective", outcome.objective)
      .integer("instructions", static_cast<std::int64_t>(instructions))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak));
  line.finish();

  const bool solved = std::string_view(outcome.status) == "solved";
  const bool stack_ok = stack_peak < board::stack_size_bytes();
  if (!stack_ok) {
    board::write("stack overflow\n");
  }
  return solved && stack_ok;
}

}  // namespace

int main() {
  bool ok = report("llt5", solve_quadratic<5>);
  ok = report("llt25", solve_quadratic<25>) && ok;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
