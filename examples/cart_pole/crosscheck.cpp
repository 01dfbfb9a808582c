// SPDX-License-Identifier: BSD-2-Clause
// The swing-up at N = 20, 40 or 80 intervals (argument), solved by the SQP
// and by Ipopt (the sailopt::ipopt component) from the same guess: the
// objectives, and the SQP's KKT residuals from the independent check.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cart_pole.hpp"
#include "ipopt_solver.hpp"
#include "kkt.hpp"
#include "sailopt/ocp/solver.hpp"

template <int kN>
int crosscheck() {
  using Nlp = sailopt::ShootingNlp<cart_pole::CartPole<kN>>;
  const auto nlp = std::make_unique<Nlp>();
  typename Nlp::Vector guess;
  if (!nlp->initial_guess(guess)) return 1;
  const auto sqp = std::make_unique<sailopt::OcpSqp<Nlp>>();
  const auto& r = sqp->solve(*nlp, guess);
  const sailopt::NlpKkt k = sailopt::kkt_residuals(*nlp, r.x, r.y, r.y_bound);
  const auto ipopt = sailopt::solve_with_ipopt(*nlp, guess, sailopt::IpoptOptions::crosscheck());
  const double relative = std::abs(r.objective - ipopt.objective) / std::max(1.0, std::abs(ipopt.objective));
  const sailopt::SqpSettings& s = sqp->settings();
  std::printf("N = %d: sqp %s, %d iterations, objective %.12g; ipopt %s, %d iterations, objective %.12g\n", kN,
              sailopt::to_string(r.status), r.iterations, r.objective, ipopt.status.c_str(), ipopt.iterations,
              ipopt.objective);
  std::printf("relative difference %.1e; independent KKT check of the SQP: %.1e %.1e %.1e; of Ipopt: %.1e %.1e %.1e\n",
              relative, k.stationarity, k.feasibility, k.complementarity, ipopt.kkt.stationarity,
              ipopt.kkt.feasibility, ipopt.kkt.complementarity);
  // 1e-8: both solvers at the same KKT point; the residuals at the
  // tolerances the SQP reports it met.
  const bool ok = r.solved() && ipopt.success && relative <= 1e-8 && k.stationarity <= s.stationarity_tol &&
                  k.feasibility <= s.feasibility_tol && k.complementarity <= s.complementarity_tol;
  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20;
  switch (n) {
    case 20: return crosscheck<20>();
    case 40: return crosscheck<40>();
    case 80: return crosscheck<80>();
    default: std::fprintf(stderr, "crosscheck: N must be 20, 40 or 80\n"); return 2;
  }
}
