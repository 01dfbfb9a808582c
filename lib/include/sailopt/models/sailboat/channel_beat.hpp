// SPDX-License-Identifier: BSD-2-Clause
// The sailing task of the controller: beat to windward in a
// channel, as an OcpProblem with a fixed (measured) initial state.
//
//   state    x = (gamma, px, py, vx, vy, alpha_prev)   (paper (1), plus the sail
//            angle applied in the previous interval)
//   controls u = (omega, alpha, s)                     (paper (3), plus the channel's slack s)
//   params   p = the true wind w (m/s), measured each control period (kNp = 2)
//   step     (gamma .. vy)+ = RK4 of the paper's dynamics (4)-(20) in the wind p,
//            alpha_prev+ = alpha                        (a discrete map, kDiscrete)
//   cost     sum_i [ w_omega omega_i^2 + w_dalpha (alpha_i - alpha_prev_i)^2 + rho s_i ]
//            - e_up' p_N - kappa |v_N|^2 / 2,   e_up = -w / |w|: the progress
//            against the wind, and the terminal value of the boat's speed
//   rows     -W/2 - s_i <= py_i <= W/2 + s_i         (i < N; the channel, soft)
//   bounds   |omega| <= omega_l, |alpha| <= phi_l, |gamma_i| <= phi_l (i = 1..N),
//            s >= 0: the paper's (47) with erratum E3, and the slack's sign.
//
// Why the previous alpha is a state, not a parameter: the penalty on changes
// of alpha must couple consecutive intervals inside the horizon (alpha_i -
// alpha_{i-1} for every i), not only the first one against the last applied
// value; a state carries alpha_{i-1} to stage i for every i, and for i = 0 it
// is the measured actuator position, part of the measured x0. It also keeps
// the runtime parameters the wind alone (kNp = 2).
//
// Why the channel is soft with an exact l1 penalty: with hard rows a measured
// state outside the channel (a gust, a late tack) makes the QP infeasible;
// the slack keeps every problem feasible, and for rho above the rows'
// multipliers the minimiser is that of the hard problem whenever it exists
// (exact penalty, Nocedal & Wright theorem 17.3). BasicHardChannelBeat is
// the task with the channel the hard row |py| <= W/2; BasicChannelBeat
// softens that row (ocp/soft.hpp), which adds the slack s and its cost rho s.
//
// Why tacks need a second start: a tack flips the sail across the stall
// peaks of (14) (alpha from +9.6 to -9.6 deg), which no local step from a
// plan on one board reaches; warm-started, the SQP stays on the board and
// rides the channel's side (measured). Near a side the problem offers a
// tack start (alternative_guess); the controller solves both and keeps the
// lower cost, so the optimiser decides when to tack and how.
//
// BasicChannelBeat<Scalar>: the task in the scalar it computes in (its
// weights and sizes too); ChannelBeat is the double one.
#pragma once

#include <array>
#include <cmath>

#include "sailopt/models/sailboat/model.hpp"
#include "sailopt/models/sailboat/params.hpp"
#include "sailopt/ocp/integrator.hpp"
#include "sailopt/ocp/problem.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"
#include "sailopt/ocp/soft.hpp"

namespace sailopt {

// Indices beyond the paper's state and controls.
inline constexpr int kAlphaPrev = 5, kBeatStateDim = 6;
inline constexpr int kSlack = 2, kBeatControlDim = 3;

// The model's statuses, and the one the task adds.
enum class BeatStatus : unsigned char {
  kOk,
  kZeroBoatSpeed,     // ModelStatus::kZeroBoatSpeed
  kZeroApparentWind,  // ModelStatus::kZeroApparentWind
  kNonFinite,         // ModelStatus::kNonFinite
  kNoWind,            // |w| below min_wind: the upwind direction of the cost is undefined
};

constexpr const char* to_string(BeatStatus s) {
  switch (s) {
    case BeatStatus::kOk: return "ok";
    case BeatStatus::kZeroBoatSpeed: return "zero_boat_speed";
    case BeatStatus::kZeroApparentWind: return "zero_apparent_wind";
    case BeatStatus::kNonFinite: return "non_finite";
    case BeatStatus::kNoWind: return "no_wind";
  }
  return "unknown";
}

constexpr BeatStatus to_beat_status(ModelStatus s) {
  switch (s) {
    case ModelStatus::kOk: return BeatStatus::kOk;
    case ModelStatus::kZeroBoatSpeed: return BeatStatus::kZeroBoatSpeed;
    case ModelStatus::kZeroApparentWind: return BeatStatus::kZeroApparentWind;
    case ModelStatus::kNonFinite: return BeatStatus::kNonFinite;
  }
  return BeatStatus::kNonFinite;
}

// The documented weights and sizes of the task.
template <std::floating_point S = double>
struct BasicChannelBeatSettings {
  S dt = S(0.3);             // s, the tack10 grid (50)
  S width = 40;              // m, channel width W: |py| <= W/2
  // m / (rad/s)^2: a full-rate turn (2 deg/s) over the 10 intervals costs
  // 10 * 10 * 0.0349^2 = 0.12 m of progress, ~1% of the 13 m a horizon makes.
  S w_omega = 10;
  // m / rad^2: flipping the sail in one interval (19.2 deg, a tack) costs
  // 0.11 m; spread over the horizon much less: a damping, not a veto.
  S w_dalpha = 1;
  // s^2/m: the value of the kinetic energy the boat carries past the
  // horizon, kappa |v_N|^2 / 2 metres of progress. Without it the 3 s horizon
  // trades speed for height at its end (pinches: measured 64% of the
  // close-hauled VMG, the boat riding the channel's side). kappa is the
  // steady state's costate: at the close-hauled optimum (37)-(39) the
  // gradient of the average-progress value function, lambda = (I - A)^-T r
  // (A the RK4 step's Jacobian in (gamma, v), r that of the progress per
  // step), is (0.0002, 0.5568 v_x*, 0.5542 v_y*) in (gamma, v_x, v_y), and
  // kappa |v|^2 / 2 has that gradient on either board (test "mpc: the
  // terminal weight is the close-hauled costate").
  S kappa = S(0.555);
  // The tack start the controller compares with its plan (alternative_guess):
  // offered within tack_room (m) of a side, unless sailing away from it
  // faster than board_speed (m/s). 8 m is 2 s of v_y* = 3.8 m/s: over four
  // seeded winds it offers the tack at about a fifth of the steps, and a
  // smaller room tacks late enough to leave the channel.
  S tack_room = 8;
  S board_speed = 1;
  // m/s: below this the upwind direction -w/|w| of the cost is not used.
  S min_wind = S(0.5);
};
using ChannelBeatSettings = BasicChannelBeatSettings<double>;

template <std::floating_point ScalarType = double>
struct BasicHardChannelBeat : OcpDefaults<kBeatStateDim, kBeatControlDim - 1, 10, ScalarType> {
  using Scalar = ScalarType;
  using OcpDefaults<kBeatStateDim, kBeatControlDim - 1, 10, ScalarType>::kNx;
  using OcpDefaults<kBeatStateDim, kBeatControlDim - 1, 10, ScalarType>::kNu;
  using OcpDefaults<kBeatStateDim, kBeatControlDim - 1, 10, ScalarType>::kN;
  static constexpr int kNp = 2, kNg = 1;
  static constexpr Integrator kIntegrator = Integrator::kDiscrete;
  // Positions enter every function affinely (p' = v, the cost -e_up' p_N,
  // the channel row): first derivatives only.
  static constexpr std::array<bool, kNx + kNu> kSeeded = {true, false, false, true, true, true, true, true};
  static constexpr std::array<bool, kNx> kBoundedStates = {true, false, false, false, false, false};
  using Status = BeatStatus;

  BasicChannelBeatSettings<Scalar> task{};
  BasicModelParams<Scalar> params = kPaperParamsIn<Scalar>;

  // The model's constants (ShootingNlp::check() calls it first).
  ParamsStatus check() const { return check_params(params); }

  // One interval: RK4 (one step, as the paper's NLP) of the paper's model in
  // the wind p, and the sail angle remembered.
  template <class T>
  Status discrete_step(const Stage<kNp, Scalar>& s, const Values<T, kNx>& x, const Values<T, kNu>& u,
                       Values<T, kNx>& next) const {
    State<T> boat, boat_next;
    for (int k = 0; k < kStateDim; ++k) boat[k] = x[k];
    const Control<T> c = {u[kOmega], u[kAlpha]};
    const BasicWind<Scalar> w{s.p[0], s.p[1]};
    const auto f = [&](const State<T>& xs, State<T>& xdot) { return dynamics(xs, c, params, w, xdot); };
    const ModelStatus st = rk4<1>(f, boat, s.dt, boat_next);
    if (st != ModelStatus::kOk) return to_beat_status(st);
    for (int k = 0; k < kStateDim; ++k) next[k] = boat_next[k];
    next[kAlphaPrev] = u[kAlpha];
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const Stage<kNp, Scalar>&, const Values<T, kNx>& x, const Values<T, kNu>& u) const {
    const T change = u[kAlpha] - x[kAlphaPrev];
    T cost = task.w_omega * square(u[kOmega]);
    cost += task.w_dalpha * square(change);
    return cost;
  }
  // -(e_up' p_N + kappa |v_N|^2 / 2): minus the distance made good against
  // the measured wind and the value of the speed the boat ends with.
  template <class T>
  T terminal_cost(const Stage<kNp, Scalar>& s, const Values<T, kNx>& x) const {
    const Scalar speed = std::hypot(s.p[0], s.p[1]);
    const Scalar ux = -s.p[0] / speed, uy = -s.p[1] / speed;
    T upwind = ux * x[kPx];
    upwind += uy * x[kPy];
    T energy = square(x[kVx]);
    energy += square(x[kVy]);
    upwind += (Scalar(0.5) * task.kappa) * energy;
    return -upwind;
  }
  template <class T>
  void path_constraints(const Stage<kNp, Scalar>&, const Values<T, kNx>& x, const Values<T, kNu>&,
                        Values<T, kNg>& g) const {
    g[0] = x[kPy];  // |py| <= W/2
  }
  // The measurement check the controller calls before it uses x0 and p.
  template <class StateVec>
  Status check_measurement(const StateVec&, const Values<Scalar, kNp>& wind) const {
    if (!std::isfinite(wind[0]) || !std::isfinite(wind[1])) return Status::kNonFinite;
    return std::hypot(wind[0], wind[1]) >= task.min_wind ? Status::kOk : Status::kNoWind;
  }

  template <class Data>
  void defaults(Data& d) const {
    d.dt = task.dt;
    d.parameters = {params.wind_x, params.wind_y};
    d.x0 = initial_state<typename Data::StateVec>();
    for (int i = 0; i <= kN; ++i) {
      d.x_lower[i][kGamma] = -params.angle_limit;  // (47), E3
      d.x_upper[i][kGamma] = params.angle_limit;
      if (i == kN) break;
      d.u_lower[i] << -params.turn_rate_limit, -params.angle_limit;
      d.u_upper[i] << params.turn_rate_limit, params.angle_limit;
      d.g_lower[i][0] = -Scalar(0.5) * task.width;
      d.g_upper[i][0] = Scalar(0.5) * task.width;
    }
  }
  // The close-hauled optimum (37)-(39) on the starboard board, at the centre line.
  template <class StateVec>
  static StateVec initial_state() {
    using V = typename StateVec::Scalar;
    StateVec x0;
    x0 << V(deg_to_rad(-0.3922)), V(0), V(0), V(4.6432), V(3.8115), V(deg_to_rad(9.6073));
    return x0;
  }
  // Hold the course: the sail at the close-hauled angle on the current board.
  template <class StateVec, class Controls>
  void initial_guess(const StateVec& x0, Controls& u) const {
    hold_board(x0[kVy] >= 0 ? Scalar(1) : Scalar(-1), u);
  }
  // The controller's second start (ocp/controller.hpp): tack now, away from
  // the nearer side of the channel, whenever the boat is within tack_room of
  // it and not sailing away from it (v_y towards it above -board_speed). The
  // optimiser compares it with the plan and keeps the better: this decides
  // when to tack, not how.
  template <class StateVec, class Controls>
  bool alternative_guess(const StateVec& x0, const Values<Scalar, kNp>&, Controls& u) const {
    const Scalar side = x0[kPy] > 0 ? Scalar(1) : Scalar(-1);
    if (Scalar(0.5) * task.width - side * x0[kPy] > task.tack_room || side * x0[kVy] < -task.board_speed)
      return false;
    tack(side, u);
    return true;
  }

 private:
  // The turn of the paper's tack10 optimum from its third interval on (head
  // up at the full rate, flip the sail, bear away), mirrored for the board.
  template <class Controls>
  void tack(Scalar side, Controls& u) const {
    constexpr Scalar kTurn[kN] = {-1.0, -1.0, 0.06, 1.0, 1.0, 1.0, 0.43, -0.52, 0.0, 0.0};
    constexpr Scalar kSail = deg_to_rad(9.6073);
    for (int i = 0; i < kN; ++i) {
      const Scalar sail = i < 3 ? side : -side;
      u[i] << side * kTurn[i] * params.turn_rate_limit, sail * kSail;
    }
  }
  template <class Controls>
  static void hold_board(Scalar side, Controls& u) {
    constexpr Scalar kSail = deg_to_rad(9.6073);
    for (auto& ui : u) ui << Scalar(0), side * kSail;
  }

 public:
};

// The channel soft on both sides, one slack: rho = 100 m of progress per m
// of slack and interval, 50x the ~2 m of progress one metre of lateral room
// buys at the close-hauled course (vx / vy = 1.22, counted on two boards),
// so the l1 penalty is exact in practice.
struct SoftChannel {
  static constexpr std::array<SoftConstraint, 1> kSoft = {
      SoftConstraint{SoftKind::kPathRow, 0, SoftSide::kBoth, 100.0}};
};

template <std::floating_point ScalarType = double>
struct BasicChannelBeat : Softened<BasicHardChannelBeat<ScalarType>, SoftChannel> {};
static_assert(BasicChannelBeat<>::kNu == kBeatControlDim && BasicChannelBeat<>::slack(0) == kSlack);

using ChannelBeat = BasicChannelBeat<double>;
using ChannelBeatNlp = ShootingNlp<ChannelBeat>;

}  // namespace sailopt
