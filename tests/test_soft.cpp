// SPDX-License-Identifier: BSD-2-Clause
// Constraints a measured state breaks: stage-0 rows on x_0 alone, and soft
// constraints (ocp/soft.hpp), their exactness and their closed loop.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <memory>

#include "kkt.hpp"
#include "unicycle.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/soft.hpp"

using namespace sailopt;

namespace {

// The unicycle measured on the obstacle's lowest point, kScale * 1e-7
// inside it in the row's value (|p - c|^2 = r^2 - kScale 1e-7), driving
// along +x at 1 m/s: tangent to the circle, so node 1 is outside it by
// ~0.06 m^2 whatever the control. The stage-0 row depends on the measured
// x_0 alone.
template <int kScale = 1>
struct OnTheObstacle : unicycle::Problem {
  static constexpr double kInside = kScale * 1e-7;  // m^2, the stage-0 row's violation
  template <class Data>
  void defaults(Data& d) const {
    unicycle::Problem::defaults(d);
    d.x0 << kObstacleX, kObstacleY - std::sqrt(kRadius * kRadius - kInside), 0.0, 1.0;
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui << 0.0, 0.0;
  }
};

// A double integrator against a wall: position p and speed v, force a,
// discrete exact steps; it tracks p_ref, the wall is p <= 1 (a state bound)
// and a path row p + v / 2 <= 1.1 (stopping room). Linear dynamics and
// quadratic costs: one local solution, so the soft and hard solutions can
// be compared to the solver's tolerance.
template <int kRef100>  // p_ref in centimetres
struct Wall : OcpDefaults<2, 1, 20> {
  static constexpr int kNg = 1;
  static constexpr Integrator kIntegrator = Integrator::kDiscrete;
  static constexpr std::array<bool, kNx> kBoundedStates = {true, false};
  static constexpr double kDt = 0.1, kRef = kRef100 / 100.0, kWall = 1.0, kRoom = 1.1;

  template <class T>
  Status discrete_step(const Stage<kNp>& s, const Values<T, kNx>& x, const Values<T, kNu>& u,
                       Values<T, kNx>& next) const {
    next[0] = x[0] + s.dt * x[1] + (0.5 * s.dt * s.dt) * u[0];
    next[1] = x[1] + s.dt * u[0];
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const Stage<kNp>&, const Values<T, kNx>& x, const Values<T, kNu>& u) const {
    const T e = x[0] - kRef;
    return e * e + 0.1 * (x[1] * x[1]) + 0.01 * (u[0] * u[0]);
  }
  template <class T>
  T terminal_cost(const Stage<kNp>&, const Values<T, kNx>& x) const {
    const T e = x[0] - kRef;
    return 10.0 * (e * e) + x[1] * x[1];
  }
  template <class T>
  void path_constraints(const Stage<kNp>&, const Values<T, kNx>& x, const Values<T, kNu>&, Values<T, kNg>& g) const {
    g[0] = x[0] + 0.5 * x[1];
  }
  template <class Data>
  void defaults(Data& d) const {
    d.dt = kDt;
    d.x0 << 0.0, 0.0;
    for (int i = 0; i <= kN; ++i) {
      d.x_upper[i][0] = kWall;
      if (i == kN) break;
      d.u_lower[i][0] = -1.0;
      d.u_upper[i][0] = 1.0;
      d.g_upper[i][0] = kRoom;
    }
  }
  template <class StateVec, class Controls>
  void initial_guess(StateVec&, Controls& u) const {
    for (auto& ui : u) ui << 0.0;
  }
};

// The wall and the stopping room soft, with weight kL1 per unit and stage.
template <int kL1>
struct WallSoftly {
  static constexpr std::array<SoftConstraint, 2> kSoft = {
      SoftConstraint{SoftKind::kState, 0, SoftSide::kUpper, kL1, 0.0, 1, Wall<90>::kN},
      SoftConstraint{SoftKind::kPathRow, 0, SoftSide::kUpper, kL1}};
};
// The same with an l2 weight too (the slack then curved).
struct WallSoftlyL2 {
  static constexpr std::array<SoftConstraint, 2> kSoft = {
      SoftConstraint{SoftKind::kState, 0, SoftSide::kUpper, 100.0, 10.0},
      SoftConstraint{SoftKind::kPathRow, 0, SoftSide::kUpper, 100.0, 10.0}};
};

template <class Nlp>
const typename OcpSqp<Nlp>::Result& verified(OcpSqp<Nlp>& sqp, Nlp& nlp, const char* name) {
  typename Nlp::Vector guess;
  REQUIRE(nlp.initial_guess(guess));
  const auto& r = sqp.solve(nlp, guess);
  const NlpKkt k = kkt_residuals(nlp, r.x, r.y, r.y_bound);
  INFO(name << ": " << to_string(r.status) << " after " << r.iterations << " iterations; independent check "
            << k.stationarity << ", " << k.feasibility << ", " << k.complementarity);
  REQUIRE(r.solved());
  // The SQP's tolerances (settings.hpp), re-measured by the independent check.
  CHECK(k.stationarity <= 1e-8);
  CHECK(k.feasibility <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
  return r;
}

// The largest distance between two solutions' states and controls of P
// (the soft one's slacks left out).
template <class HardNlp, class SoftNlp>
double distance(const typename HardNlp::Vector& hard, const typename SoftNlp::Vector& soft) {
  double d = 0.0;
  for (int i = 0; i <= HardNlp::kN; ++i) {
    for (int k = 0; k < HardNlp::kNx; ++k)
      d = std::max(d, std::abs(hard[HardNlp::state_index(i, k)] - soft[SoftNlp::state_index(i, k)]));
    if (i == HardNlp::kN) break;
    for (int k = 0; k < HardNlp::kNu; ++k)
      d = std::max(d, std::abs(hard[HardNlp::control_index(i, k)] - soft[SoftNlp::control_index(i, k)]));
  }
  return d;
}

}  // namespace

TEST_CASE("soft constraints: a stage-0 row the measured state violates by 1e-7 is left out of the QP", "[soft]") {
  using Nlp = ShootingNlp<OnTheObstacle<>>;
  ControllerSettings settings;
  SECTION("one solve: the SQP converges, and its residual still reports the row") {
    auto nlp = std::make_unique<Nlp>();
    auto sqp = std::make_unique<OcpSqp<Nlp>>(settings.sqp);
    typename Nlp::Vector guess;
    REQUIRE(nlp->initial_guess(guess));
    const auto& r = sqp->solve(*nlp, guess);
    INFO(to_string(r.status) << " after " << r.iterations << " iterations, feasibility " << r.kkt.feasibility);
    REQUIRE(r.solved());
    // The row's value is reported: the measured 1e-7 (up to rounding of
    // r^2 = 0.64 in the row, 1e-16), within the controller's 1e-6.
    CHECK(r.kkt.feasibility >= 0.99 * OnTheObstacle<>::kInside);
    CHECK(r.kkt.feasibility <= settings.sqp.feasibility_tol);
  }
  SECTION("closed loop: converged at every step, no fallback") {
    auto controller = std::make_unique<Controller<OnTheObstacle<>>>(OnTheObstacle<>{}, settings);
    typename Nlp::StateVec x = controller->nlp().data().x0;
    controller->reset(x, {});
    for (int k = 0; k < 10; ++k) {
      const auto r = controller->step(x, {});
      INFO("step " << k << ": " << to_string(r.status) << ", " << to_string(r.sqp_status));
      CHECK(r.status == ControlStatus::kConverged);
      CHECK_FALSE(r.fallback);
      Values<double, 4> xs, next;
      Values<double, 2> us;
      for (int j = 0; j < 4; ++j) xs[j] = x[j];
      for (int j = 0; j < 2; ++j) us[j] = r.u[j];
      REQUIRE(step(controller->nlp().problem(), controller->nlp().stage(0), xs, us, next) ==
              DefaultStatus::kOk);
      for (int j = 0; j < 4; ++j) x[j] = next[j];
    }
  }
  SECTION("a violation above the feasibility tolerance: the iteration cap, the plan applied, no fallback") {
    using Deep = OnTheObstacle<10000>;  // 1e-3 m^2 inside
    auto controller = std::make_unique<Controller<Deep>>(Deep{}, settings);
    const auto x0 = controller->nlp().data().x0;
    controller->reset(x0, {});
    const auto r = controller->step(x0, {});
    CHECK(r.status == ControlStatus::kIterationCap);
    CHECK_FALSE(r.fallback);
    CHECK(r.safe);
    // The rest of the problem is solved: only the row's own value is left.
    CHECK(r.kkt.stationarity <= settings.sqp.stationarity_tol);
    CHECK(r.kkt.feasibility == Approx(Deep::kInside).epsilon(1e-6));
  }
}

TEST_CASE("soft constraints: above the hard solution's multipliers the l1 penalty reaches the hard solution",
          "[soft]") {
  using Hard = ShootingNlp<Wall<150>>;  // p_ref beyond the wall: the wall and the room bind
  using Soft = ShootingNlp<Softened<Wall<150>, WallSoftly<1000>>>;
  auto hard_nlp = std::make_unique<Hard>();
  auto hard_sqp = std::make_unique<OcpSqp<Hard>>();
  const auto& hard = verified(*hard_sqp, *hard_nlp, "hard");
  const double largest = std::max(hard.y.cwiseAbs().maxCoeff(), hard.y_bound.cwiseAbs().maxCoeff());
  INFO("the hard solution's largest multiplier " << largest);
  REQUIRE(largest > 1.0);  // the constraints bind: the test compares something
  REQUIRE(largest < 1000.0);
  auto soft_nlp = std::make_unique<Soft>();
  auto soft_sqp = std::make_unique<OcpSqp<Soft>>();
  const auto& soft = verified(*soft_sqp, *soft_nlp, "soft");
  // The same solution, to the SQP's tolerances (1e-9 feasibility, 1e-8
  // stationarity on a problem of unit scale).
  CHECK(distance<Hard, Soft>(hard.x, soft.x) <= 1e-8);
  CHECK(slack_use<Soft>(soft.x, 1e-8).count == 0);
  CHECK(soft.objective == Approx(hard.objective).margin(1e-8));

  SECTION("below them the slacks are used: another solution, of lower cost") {
    using Cheap = ShootingNlp<Softened<Wall<150>, WallSoftly<1>>>;
    auto nlp = std::make_unique<Cheap>();
    auto sqp = std::make_unique<OcpSqp<Cheap>>();
    const auto& r = verified(*sqp, *nlp, "weight 1");
    const SlackUse use = slack_use<Cheap>(r.x, 1e-6);
    CHECK(use.count > 0);
    CHECK(use.largest > 1e-3);
    CHECK(distance<Hard, Cheap>(hard.x, r.x) > 1e-3);
    CHECK(r.objective < hard.objective - 1e-3);
  }
}

TEST_CASE("soft constraints: a disturbance past a soft bound, slack in the plan, and back inside", "[soft]") {
  // Pushed to p = 1.2, beyond the wall, at 1 m/s towards it: no force
  // |a| <= 1 brings node 1 back within the wall (p_1 >= 1.295).
  Eigen::Vector2d pushed(1.2, 1.0);
  ControllerSettings settings;
  SECTION("soft: converged, positive slack, and the state returns within the wall") {
    using P = Softened<Wall<90>, WallSoftlyL2>;
    auto controller = std::make_unique<Controller<P>>(P{}, settings);
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    controller->reset(x, {});
    x = pushed;
    double worst_after = 0.0;
    for (int k = 0; k < 40; ++k) {
      const auto r = controller->step(x, {});
      INFO("step " << k << ": " << to_string(r.status) << ", " << to_string(r.sqp_status));
      REQUIRE(r.status == ControlStatus::kConverged);
      REQUIRE_FALSE(r.fallback);
      if (k == 0) {
        // The first interval's slacks are in the applied control (the
        // rest of the plan is shifted into plan()).
        CHECK(r.u[P::slack(0)] >= 0.295 - 1e-6);  // node 1 beyond the wall by at least 0.295 m
        CHECK(r.u[0] == Approx(-1.0).margin(1e-9));  // full braking
      }
      x = Eigen::Vector2d(x[0] + 0.1 * x[1] + 0.005 * r.u[0], x[1] + 0.1 * r.u[0]);
      if (k >= 30) worst_after = std::max(worst_after, x[0]);
    }
    // Braking at |a| = 1 from 1 m/s takes 1 s (to p = 1.7) and the way back
    // as long: inside after 3 s, to the controller's feasibility tolerance.
    CHECK(worst_after <= Wall<90>::kWall + 1e-6);
  }
  SECTION("hard: the same push falls back (documented)") {
    auto controller = std::make_unique<Controller<Wall<90>>>(Wall<90>{}, settings);
    controller->reset(Eigen::Vector2d::Zero(), {});
    const auto r = controller->step(pushed, {});
    CHECK(r.fallback);
    CHECK(r.status == ControlStatus::kSolverFailure);
    CHECK(r.sqp_status == SqpStatus::kLocallyInfeasible);
  }
}

namespace {
// The unicycle's obstacle row soft on its lower side (|p - c|^2 >= r^2).
struct ObstacleSoftly {
  static constexpr std::array<SoftConstraint, 1> kSoft = {SoftConstraint{SoftKind::kPathRow, 0, SoftSide::kLower, 1e3}};
};
}  // namespace

TEST_CASE("soft constraints: the unicycle's soft obstacle row reaches the hard optimum from the same guess", "[soft]") {
  using Hard = ShootingNlp<unicycle::Problem>;
  using Soft = ShootingNlp<Softened<unicycle::Problem, ObstacleSoftly>>;
  auto hard_nlp = std::make_unique<Hard>();
  auto hard_sqp = std::make_unique<OcpSqp<Hard>>();
  const auto& hard = verified(*hard_sqp, *hard_nlp, "hard");
  const double largest = hard.y.tail<Hard::kIneq>().cwiseAbs().maxCoeff();
  INFO("the obstacle rows' largest multiplier " << largest);
  REQUIRE(largest > 0.0);  // the obstacle binds
  REQUIRE(largest < ObstacleSoftly::kSoft[0].l1);
  auto soft_nlp = std::make_unique<Soft>();
  auto soft_sqp = std::make_unique<OcpSqp<Soft>>();
  const auto& soft = verified(*soft_sqp, *soft_nlp, "soft");
  // A non-convex problem: the same local optimum (the guess's side of the
  // obstacle), to the SQP's tolerances.
  CHECK(distance<Hard, Soft>(hard.x, soft.x) <= 1e-7);
  CHECK(slack_use<Soft>(soft.x, 1e-8).count == 0);
  CHECK(soft.objective == Approx(hard.objective).margin(1e-8));
}

namespace {
// Every node's state on a path under the obstacle (its lowest point 0.1 m
// below the obstacle's), the controls the differences along it: the
// unicycle's own guess steers above it.
void path_under(std::array<Eigen::Vector4d, unicycle::Problem::kN + 1>& x,
                std::array<Eigen::Vector2d, unicycle::Problem::kN>& u) {
  using U = unicycle::Problem;
  constexpr double kPi = 3.141592653589793, kDepth = U::kRadius - U::kObstacleY + 0.1;
  for (int i = 0; i <= U::kN; ++i) {
    const double s = static_cast<double>(i) / U::kN;
    const double slope = -kDepth * kPi / U::kTargetX * std::cos(kPi * s);
    x[i] << U::kTargetX * s, -kDepth * std::sin(kPi * s), std::atan(slope), 1.4 * std::sin(kPi * s);
  }
  for (int i = 0; i < U::kN; ++i) {
    const Eigen::Vector4d d = (x[i + 1] - x[i]) / U::kDt;
    u[i] << std::clamp(d[3], -1.0, 1.0), std::clamp(d[2], -1.5, 1.5);
  }
}
// The plan's side of the obstacle: the sign of py - c_y at the node nearest
// its centre's x.
template <class C>
double side_of_obstacle(const C& controller) {
  using Nlp = ShootingNlp<unicycle::Problem>;
  int nearest = 0;
  for (int i = 0; i <= Nlp::kN; ++i) {
    const auto& x = controller.plan().x;
    if (std::abs(x[Nlp::state_index(i, 0)] - unicycle::Problem::kObstacleX) <
        std::abs(x[Nlp::state_index(nearest, 0)] - unicycle::Problem::kObstacleX))
      nearest = i;
  }
  return controller.plan().x[Nlp::state_index(nearest, 1)] - unicycle::Problem::kObstacleY;
}
}  // namespace

TEST_CASE("soft constraints: a controller's cold start from a state guess keeps the guess's side", "[soft]") {
  using C = Controller<unicycle::Problem>;
  const Eigen::Vector4d x0 = Eigen::Vector4d::Zero();
  auto own = std::make_unique<C>();
  own->reset(x0, {});
  auto guided = std::make_unique<C>();
  std::array<Eigen::Vector4d, unicycle::Problem::kN + 1> states;
  std::array<Eigen::Vector2d, unicycle::Problem::kN> controls;
  path_under(states, controls);
  guided->reset(x0, {}, states, controls);
  // Two local optima, one on each side: the problem's guess above, the
  // caller's path below (the obstacle's edge is 0.8 m from its centre).
  CHECK(side_of_obstacle(*own) > 0.7);
  CHECK(side_of_obstacle(*guided) < -0.7);
  const auto r = guided->step(x0, {});
  CHECK(r.status == ControlStatus::kConverged);
  CHECK(r.iterations <= 1);  // the cold start converged: the first step starts at its solution
}
