// SPDX-License-Identifier: BSD-2-Clause
// The polar diagram: steady states of models/sailboat/steady_state.hpp
// swept by host/polar_command.hpp, checked against the paper, the model's
// own equations, Ipopt and symmetry.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "polar_command.hpp"
#include "sailopt/core/sqp.hpp"
#include "solvers.hpp"

using namespace sailopt;

namespace {

constexpr double kPi = std::numbers::pi;
double rad(double deg) { return deg * kPi / 180.0; }

// A small grid that reaches below the course-theorem limit (0 deg) and dead downwind.
PolarOptions small_grid(bool crosscheck) {
  PolarOptions o;
  o.winds = {3.0, 9.0};
  o.from_deg = 0.0;
  o.to_deg = 180.0;
  o.step_deg = 10.0;
  o.crosscheck = crosscheck;
  return o;
}

// The angle between v and the direction the wind comes from, -w, computed
// here from the dot product (independent of true_wind_angle()).
double angle_off_the_wind(double vx, double vy, const Wind& w) {
  const double c = -(vx * w.x + vy * w.y) / (std::hypot(vx, vy) * std::hypot(w.x, w.y));
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// One RK4 step of the model at the reported point, in the reported wind.
State<double> rk4_of(const SteadyPoint& p) {
  ModelParams params = kPaperParams;
  params.wind_x = p.true_wind.x;
  params.wind_y = p.true_wind.y;
  State<double> next{};
  REQUIRE(rk4_step(p.state, p.control, 0.1, params, next) == ModelStatus::kOk);
  return next;
}

}  // namespace

TEST_CASE("polar: the 5 m/s best upwind VMG is the paper's close-hauled optimum (37)-(39)") {
  PolarOptions o;
  o.winds = {5.0};
  o.from_deg = 40.0;
  o.to_deg = 40.0;
  const PolarResult r = sweep_polar(o);
  REQUIRE(r.best_upwind.size() == 1);
  const SteadyPoint& p = r.best_upwind[0];
  REQUIRE(p.solved());
  CHECK(p.ipopt.agrees);
  // (37)-(39) are printed to 4 decimals: half a unit of the last digit.
  CHECK(std::abs(p.state[kVx] - 4.6432) <= 5e-5);
  CHECK(std::abs(p.state[kVy] - 3.8115) <= 5e-5);
  CHECK(std::abs(p.alpha - rad(9.6073)) <= rad(5e-5));
  CHECK(std::abs(p.gamma - rad(-0.3922)) <= rad(5e-5));
  // The issue prints 39.38 deg off the wind: half a unit of its last digit.
  CHECK(std::abs(angle_off_the_wind(p.state[kVx], p.state[kVy], p.true_wind) - rad(39.38)) <= rad(5e-3));
  CHECK(std::abs(p.vmg - 4.6432) <= 5e-5);
}

TEST_CASE("polar: the course-theorem limit is 2 atan(2 sqrt(0.01 / (10 pi))) by (20)") {
  // C_D/C_L = 0.01/C_L + C_L/(10 pi) is least, 2 sqrt(0.01/(10 pi)), at
  // C_L = sqrt(0.1 pi), which (14) reaches within |phi| <= 12 deg.
  REQUIRE(max_lift_coefficient(kPaperParams) >= std::sqrt(0.1 * kPi));
  const double eps = std::atan(2.0 * std::sqrt(0.01 / (10.0 * kPi)));
  CHECK(std::abs(min_drag_angle(kPaperParams) - eps) <= 1e-12);  // rounding of a few operations
  CHECK(std::abs(min_steady_true_wind_angle(kPaperParams) - 2.0 * eps) <= 1e-12);
}

TEST_CASE("polar: every solved grid point is a steady state on its course within the bounds") {
  const PolarResult r = sweep_polar(small_grid(true));
  REQUIRE(r.points.size() == 2 * 19);
  CHECK(r.failures == 0);
  CHECK(r.ipopt_disagreements == 0);
  for (const SteadyPoint& p : r.points) {
    INFO("wind " << p.wind << " twa " << p.twa_deg << " status " << p.status);
    if (p.twa_deg <= 4.0) {  // below 2 eps_min = 4.087 deg (previous test): impossible
      CHECK(p.status == "no_steady_state");
      CHECK(p.reason.find("course theorem") != std::string::npos);
      continue;
    }
    REQUIRE(p.solved());
    const State<double> next = rk4_of(p);
    // Periodicity: the SQP's feasibility tolerance is 1e-9.
    for (int k : {kGamma, kVx, kVy}) CHECK(std::abs(next[k] - p.state[k]) <= 1e-9);
    // The course: the velocity makes the grid's angle with the wind (rounding of acos near 0 and pi: 1e-7 rad).
    CHECK(std::abs(angle_off_the_wind(p.state[kVx], p.state[kVy], p.true_wind) - rad(p.twa_deg)) <= 1e-7);
    CHECK(std::abs(std::hypot(p.state[kVx], p.state[kVy]) - p.speed) <= 1e-12);
    CHECK(p.state[kVx] > 0.0);
    // Bounds (33): the SQP keeps bounds at every iterate, exactly.
    CHECK(std::abs(p.alpha) <= kPaperParams.angle_limit);
    CHECK(std::abs(p.gamma) <= kPaperParams.angle_limit);
    CHECK(std::abs(p.control[kOmega]) <= kPaperParams.turn_rate_limit);
  }
}

TEST_CASE("polar: below the course-theorem limit neither solver finds a steady state") {
  // At 3 deg, from the steady state at 5 deg: the proof says none exists.
  const Wind w5 = course_wind(5.0, rad(5.0), WindSide::kStarboard), w3 = course_wind(5.0, rad(3.0), WindSide::kStarboard);
  ModelParams p5 = kPaperParams, p3 = kPaperParams;
  p5.wind_x = w5.x, p5.wind_y = w5.y, p3.wind_x = w3.x, p3.wind_y = w3.y;
  CourseSpeedNlp at5(SteadyStateProblem<SteadyGoal::kCourseSpeed>{p5}), at3(SteadyStateProblem<SteadyGoal::kCourseSpeed>{p3});
  auto sqp = std::make_unique<OcpSqp<CourseSpeedNlp>>();
  CourseSpeedNlp::Vector x;
  REQUIRE(at5.initial_guess(x));
  const auto& r5 = sqp->solve(at5, x);
  REQUIRE(r5.solved());
  const CourseSpeedNlp::Vector x5 = r5.x;
  CHECK_FALSE(sqp->solve(at3, x5, r5.y, r5.y_bound).solved());
  CHECK_FALSE(solve_with_ipopt(at3, x5).success);
}

TEST_CASE("polar: Ipopt agrees at a seeded sample of grid points") {
  PolarOptions o;
  o.crosscheck = false;  // the sweep's own cross-check is not used here
  const PolarResult r = sweep_polar(o);
  std::mt19937 rng(16);
  std::uniform_int_distribution<std::size_t> pick(0, r.points.size() - 1);
  for (int n = 0; n < 8; ++n) {
    const std::size_t i = pick(rng), per_wind = r.points.size() / o.winds.size();
    const std::size_t j = i % per_wind == 0 ? i + 1 : i - 1;  // the neighbour at the same wind speed
    const SteadyPoint &p = r.points[i], &neighbour = r.points[j];
    INFO("wind " << p.wind << " twa " << p.twa_deg);
    REQUIRE(p.solved());
    REQUIRE(neighbour.solved());
    ModelParams params = kPaperParams;
    params.wind_x = p.true_wind.x;
    params.wind_y = p.true_wind.y;
    CourseSpeedNlp nlp(SteadyStateProblem<SteadyGoal::kCourseSpeed>{params});
    // Ipopt, cold, from the neighbouring angle's steady state, simulated.
    CourseSpeedNlp::Vector x = CourseSpeedNlp::Vector::Zero();
    for (int k : {kGamma, kVx, kVy}) x[CourseSpeedNlp::state_index(0, k)] = neighbour.state[k];
    for (int k = 0; k < kControlDim; ++k) x[CourseSpeedNlp::control_index(0, k)] = neighbour.control[k];
    REQUIRE(nlp.simulate(x));
    const auto ip = solve_with_ipopt(nlp, x);
    REQUIRE(ip.success);
    CHECK(std::abs(ip.objective + p.speed) <= 1e-8 * p.speed);  // Ipopt's agreement: 1e-8 relative
  }
}

TEST_CASE("polar: the wind mirrored about the course gives the same speeds") {
  PolarOptions starboard = small_grid(false), port = small_grid(false);
  port.side = WindSide::kPort;
  const PolarResult a = sweep_polar(starboard), b = sweep_polar(port);
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const SteadyPoint &p = a.points[i], &q = b.points[i];
    INFO("wind " << p.wind << " twa " << p.twa_deg);
    REQUIRE(p.status == q.status);
    if (!p.solved()) continue;
    // The model is odd under the reflection (y, gamma, alpha change sign):
    // the same optimum, up to the solver's tolerances (1e-9 feasibility).
    CHECK(std::abs(p.speed - q.speed) <= 1e-8 * p.speed);
    CHECK(std::abs(p.alpha + q.alpha) <= 1e-7);
    CHECK(std::abs(p.gamma + q.gamma) <= 1e-7);
  }
}

TEST_CASE("polar: speeds scale with the wind, and the free course beats every fixed one") {
  const PolarResult r = sweep_polar(small_grid(false));
  const std::size_t per_wind = r.points.size() / 2;
  for (std::size_t i = 0; i < per_wind; ++i) {
    const SteadyPoint &slow = r.points[i], &fast = r.points[per_wind + i];
    if (!slow.solved()) continue;
    // Forces are quadratic in s and v: a steady state at wind w scaled by k is one at k w.
    CHECK(std::abs(fast.speed / fast.wind - slow.speed / slow.wind) <= 1e-8 * slow.speed / slow.wind);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    for (std::size_t i = 0; i < per_wind; ++i) {
      const SteadyPoint& p = r.points[k * per_wind + i];
      if (!p.solved()) continue;
      // The VMG problems relax the course constraint: they are at least as good (feasibility 1e-9).
      CHECK(p.vmg <= r.best_upwind[k].vmg + 1e-9);
      CHECK(p.vmg >= r.best_downwind[k].vmg - 1e-9);
    }
  }
}
