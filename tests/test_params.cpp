// SPDX-License-Identifier: BSD-2-Clause
// Model parameters and problem data are validated at the API boundary (issue
// 17): every field out of its documented range (params.hpp, problem.hpp) is
// refused before the solve, by name, and the SQP returns invalid_input with
// problem_data, never qp_failure, evaluation_failure or solved.
#include <catch2/catch.hpp>

#include <limits>
#include <memory>

#include "paper_sqps.hpp"
#include "sailopt/models/sailboat/channel_beat.hpp"
#include "sailopt/models/sailboat/paper_problems.hpp"

using namespace sailopt;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadField {
  const char* what;
  void (*set)(ModelParams&);
  ParamsStatus expected;
};

// One bad value per way a field can be out of range: NaN, infinite, zero,
// negative (the cases: negative and zero mass, NaN angle_limit, NaN
// and infinite wind).
const BadField kBadFields[] = {
    {"rho_air NaN", [](ModelParams& p) { p.rho_air = kNan; }, ParamsStatus::kRhoAir},
    {"rho_water -1", [](ModelParams& p) { p.rho_water = -1.0; }, ParamsStatus::kRhoWater},
    {"mass -240", [](ModelParams& p) { p.mass = -240.0; }, ParamsStatus::kMass},
    {"mass 0", [](ModelParams& p) { p.mass = 0.0; }, ParamsStatus::kMass},
    {"mass +inf", [](ModelParams& p) { p.mass = kInf; }, ParamsStatus::kMass},
    {"sail_area 0", [](ModelParams& p) { p.sail_area = 0.0; }, ParamsStatus::kSailArea},
    {"lateral_area NaN", [](ModelParams& p) { p.lateral_area = kNan; }, ParamsStatus::kLateralArea},
    {"wind_x NaN", [](ModelParams& p) { p.wind_x = kNan; }, ParamsStatus::kWind},
    {"wind_y -inf", [](ModelParams& p) { p.wind_y = -kInf; }, ParamsStatus::kWind},
    {"lift_threshold NaN", [](ModelParams& p) { p.lift_threshold = kNan; }, ParamsStatus::kLiftThreshold},
    {"lift_threshold 0", [](ModelParams& p) { p.lift_threshold = 0.0; }, ParamsStatus::kLiftThreshold},
    {"angle_limit NaN", [](ModelParams& p) { p.angle_limit = kNan; }, ParamsStatus::kAngleLimit},
    {"angle_limit -0.1", [](ModelParams& p) { p.angle_limit = -0.1; }, ParamsStatus::kAngleLimit},
    {"turn_rate_limit NaN", [](ModelParams& p) { p.turn_rate_limit = kNan; }, ParamsStatus::kTurnRateLimit},
    {"min_boat_speed -1", [](ModelParams& p) { p.min_boat_speed = -1.0; }, ParamsStatus::kMinBoatSpeed},
    {"min_boat_speed 0", [](ModelParams& p) { p.min_boat_speed = 0.0; }, ParamsStatus::kMinBoatSpeed},
    {"min_apparent_wind NaN", [](ModelParams& p) { p.min_apparent_wind = kNan; }, ParamsStatus::kMinApparentWind},
};

// Solves close-hauled from its guess x0 (the guess is not simulated with the
// bad parameters: the solve must refuse them before any evaluation).
const auto& solve_close_hauled(CloseHauled& nlp, const CloseHauled::Vector& x0) {
  static auto sqp = std::make_unique<OcpSqp<CloseHauled>>();
  return sqp->solve(nlp, x0);
}

CloseHauled::Vector paper_guess() {
  CloseHauled nlp;
  CloseHauled::Vector x0;
  REQUIRE(nlp.initial_guess(x0));
  return x0;
}

}  // namespace

TEST_CASE("params: the paper's values and the edges of each range are accepted") {
  CHECK(check_params(kPaperParams) == ParamsStatus::kOk);
  ModelParams p = kPaperParams;
  p.angle_limit = kInf;      // no bound
  p.turn_rate_limit = 0.0;   // omega fixed at 0
  p.wind_x = p.wind_y = 0.0;  // calm: a singularity the model reports, not bad data
  CHECK(check_params(p) == ParamsStatus::kOk);
  CloseHauled nlp{CloseHauled::Problem(0.1, p)};
  CHECK(nlp.check() == OcpDataStatus::kOk);
}

TEST_CASE("params: every field out of its range is named by check_params") {
  for (const BadField& f : kBadFields) {
    ModelParams p = kPaperParams;
    f.set(p);
    INFO(f.what);
    CHECK(check_params(p) == f.expected);
  }
}

TEST_CASE("params: the SQP refuses bad model parameters with invalid_input, problem_data") {
  const CloseHauled::Vector x0 = paper_guess();
  for (const BadField& f : kBadFields) {
    ModelParams p = kPaperParams;
    f.set(p);
    CloseHauled nlp{CloseHauled::Problem(0.1, p)};
    INFO(f.what);
    CHECK(nlp.check() == OcpDataStatus::kBadModel);
    CHECK(nlp.problem().check() == f.expected);
    const auto& r = solve_close_hauled(nlp, x0);
    CHECK(r.status == SqpStatus::kInvalidInput);
    CHECK(r.invalid_input == InputError::kProblemData);
    CHECK(r.iterations == 0);
  }
}

TEST_CASE("params: the SQP refuses a bad step or wind in the problem data") {
  const CloseHauled::Vector x0 = paper_guess();
  struct Case {
    const char* what;
    void (*set)(CloseHauled::Data&);
    OcpDataStatus expected;
  };
  const Case cases[] = {
      {"dt -0.1", [](CloseHauled::Data& d) { d.dt = -0.1; }, OcpDataStatus::kBadStep},
      {"dt 0", [](CloseHauled::Data& d) { d.dt = 0.0; }, OcpDataStatus::kBadStep},
      {"dt NaN", [](CloseHauled::Data& d) { d.dt = kNan; }, OcpDataStatus::kBadStep},
      {"wind NaN", [](CloseHauled::Data& d) { d.parameters[0] = kNan; }, OcpDataStatus::kBadParameter},
      {"wind +inf", [](CloseHauled::Data& d) { d.parameters[1] = kInf; }, OcpDataStatus::kBadParameter},
  };
  for (const Case& c : cases) {
    CloseHauled nlp;
    c.set(nlp.data());
    INFO(c.what);
    CHECK(nlp.check() == c.expected);
    const auto& r = solve_close_hauled(nlp, x0);
    CHECK(r.status == SqpStatus::kInvalidInput);
    CHECK(r.invalid_input == InputError::kProblemData);
  }
}

TEST_CASE("params: the channel-beat task checks its model parameters too") {
  ChannelBeat task;
  CHECK(ShootingNlp<ChannelBeat>(task).check() == OcpDataStatus::kOk);
  task.params.mass = -1.0;
  CHECK(ShootingNlp<ChannelBeat>(task).check() == OcpDataStatus::kBadModel);
  CHECK(task.check() == ParamsStatus::kMass);
}
