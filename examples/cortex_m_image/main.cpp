// SPDX-License-Identifier: BSD-2-Clause
// A user's model on a Cortex-M: a cart on a rail (position, velocity; force
// as control) steered from 1 m out back to the origin by a least-squares cost,
// solved by sailopt's SQP in a firmware image built outside sailopt's
// firmware/ with sailopt_firmware_image() (CMakeLists.txt beside this file).
//
// The model is linear and the cost quadratic, so the optimum is known in
// closed form: RK4 integrates p' = v, v' = F/m exactly for a constant force
// (the solution is a polynomial of degree 2), and a finite-horizon LQR's
// Riccati recursion gives the optimal cost x0' P0 x0. The image checks the
// SQP's objective against it, then prints the board's footprint line.
#include <array>
#include <cmath>
#include <cstdint>

#include "board.hpp"
#include "footprint.hpp"
#include "json_line.hpp"
#include "sailopt/ocp/solver.hpp"

namespace {

struct Cart : sailopt::OcpDefaults<2, 1, 30> {
  // x = (position m, velocity m/s), u = force N, 30 intervals; no parameters.
  static constexpr double kMass = 2.0;                     // kg
  static constexpr double kDt = 0.1;                       // s
  static constexpr double kQp = 1.0, kQv = 0.1, kR = 0.01;  // stage weights
  static constexpr double kQf = 10.0;                      // terminal weight
  using Stage = sailopt::Stage<kNp>;

  template <class T>  // p' = v, v' = F / m
  Status dynamics(const Stage&, const std::array<T, 2>& x, const std::array<T, 1>& u, std::array<T, 2>& xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0] * (1.0 / kMass);
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const Stage&, const std::array<T, 2>& x, const std::array<T, 1>& u) const {
    return kQp * (x[0] * x[0]) + kQv * (x[1] * x[1]) + kR * (u[0] * u[0]);
  }
  template <class T>
  T terminal_cost(const Stage&, const std::array<T, 2>& x) const {
    return kQf * (x[0] * x[0] + x[1] * x[1]);
  }
  template <class Data>
  void defaults(Data& d) const {
    d.dt = kDt;
    d.x0 << 1.0, 0.0;  // the measured state: 1 m out, at rest
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui.setZero();
  }
};

using Nlp = sailopt::ShootingNlp<Cart>;
using Solver = sailopt::OcpSqp<Nlp>;

// The solver's workspace in .bss, so the stack holds only its frames.
Solver solver;

// The optimal cost x0' P0 x0 from the Riccati recursion of the exact
// discretisation x+ = A x + B u, A = [1 dt; 0 1], B = [dt^2/(2m); dt/m]:
//   P_N = Qf,  P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA.
double riccati_cost() {
  const double dt = Cart::kDt, b0 = dt * dt / (2.0 * Cart::kMass), b1 = dt / Cart::kMass;
  double p00 = Cart::kQf, p01 = 0.0, p11 = Cart::kQf;  // P, symmetric
  for (int i = 0; i < Cart::kN; ++i) {
    // A'P A with A = [1 dt; 0 1].
    const double a00 = p00, a01 = p00 * dt + p01, a11 = p00 * dt * dt + 2.0 * p01 * dt + p11;
    // B'P A (a row) and B'P B.
    const double pb0 = p00 * b0 + p01 * b1, pb1 = p01 * b0 + p11 * b1;  // P B
    const double g0 = pb0, g1 = pb0 * dt + pb1;                         // A'P B
    const double h = Cart::kR + b0 * pb0 + b1 * pb1;
    p00 = Cart::kQp + a00 - g0 * g0 / h;
    p01 = a01 - g0 * g1 / h;
    p11 = Cart::kQv + a11 - g1 * g1 / h;
  }
  return p00;  // x0 = (1, 0)
}

}  // namespace

int main() {
  board::stack_paint();
  board::instruction_counter_start();
  Nlp nlp;
  Nlp::Vector z;
  const bool guessed = nlp.initial_guess(z);
  const auto& r = solver.solve(nlp, z);
  const std::uint64_t instructions = board::instruction_counter_read();
  const std::size_t stack_peak = board::stack_peak_bytes();

  const double reference = riccati_cost();
  // The QP is the problem itself, so the objective agrees with the Riccati
  // recursion to rounding: 1e-9 relative leaves room for both computations'.
  const bool agrees = std::fabs(r.objective - reference) <= 1e-9 * reference;
  JsonLine line;
  line.text("example", "cortex_m_image")
      .text("status", sailopt::to_string(r.status))
      .integer("iterations", r.iterations)
      .number("objective", r.objective)
      .number("riccati_objective", reference)
      .number("final_position_m", r.x[Nlp::state_index(Cart::kN, 0)])
      .integer("instructions", static_cast<std::int64_t>(instructions))
      .integer("stack_peak_bytes", static_cast<std::int64_t>(stack_peak));
  line.finish();

  const bool ok = write_footprint(stack_peak) && guessed && r.solved() && agrees;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
