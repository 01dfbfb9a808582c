// SPDX-License-Identifier: BSD-2-Clause
// Receding horizon: every 50 ms the controller solves the 1 s swing-up from
// the measured state and applies the first force; the plant is the same
// model integrated with ten RK4 steps per period. Prints the angle over 3 s
// and after when the pole stays up (|theta| <= 0.05 rad to the end).
// --float: the controller in float (the plant stays in double).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "cart_pole.hpp"
#include "sailopt/ocp/controller.hpp"

template <class Scalar>
int run() {
  using Problem = cart_pole::CartPole<20, Scalar>;
  using Controller = sailopt::Controller<Problem>;
  constexpr int kSteps = 60;       // 3 s
  constexpr int kPlantSteps = 10;  // RK4 steps of the plant per period
  const auto controller = std::make_unique<Controller>();  // large: not on the stack
  const double period = controller->nlp().dt();
  Eigen::Vector4d x = controller->nlp().data().x0.template cast<double>();
  controller->reset(x.cast<Scalar>(), {});
  const cart_pole::CartPole<20> plant;
  const sailopt::Values<double, 0> none{};
  double up_from = 0.0, worst_last_second = 0.0;
  std::printf("  t s   theta rad     F N  status\n");
  for (int k = 0; k < kSteps; ++k) {
    const auto r = controller->step(x.cast<Scalar>(), {});
    std::array<double, 4> xs{x[0], x[1], x[2], x[3]}, next{};
    const std::array<double, 1> u{r.u[0]};
    const auto f = [&](const std::array<double, 4>& z, std::array<double, 4>& zdot) {
      return plant.dynamics(sailopt::Stage<0>{k, period, none}, z, u, zdot);
    };
    if (sailopt::rk4<kPlantSteps>(f, xs, period, next) != sailopt::DefaultStatus::kOk) return 1;
    x << next[0], next[1], next[2], next[3];
    const double t = (k + 1) * period;
    if (std::abs(x[1]) > 0.05) up_from = t;  // not yet up for good
    if (t > kSteps * period - 1.0 + 1e-9) worst_last_second = std::max(worst_last_second, std::abs(x[1]));
    std::printf("%5.2f %10.4f %8.2f  %s\n", t, x[1], double(r.u[0]), sailopt::to_string(r.status));
  }
  std::printf("upright (|theta| <= 0.05 rad) after t = %.2f s; largest |theta| over the last second %.2e rad\n",
              up_from, worst_last_second);
  return up_from <= 1.5 && worst_last_second <= 0.05 ? 0 : 1;
}

int main(int argc, char** argv) {
  return argc > 1 && std::strcmp(argv[1], "--float") == 0 ? run<float>() : run<double>();
}
