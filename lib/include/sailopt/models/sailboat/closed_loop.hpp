// SPDX-License-Identifier: BSD-2-Clause
// The closed loop of the channel beat, the same code on the host
// and on the target: a seeded deterministic wind, the plant (the paper's
// model integrated finely), the controller of ocp/controller.hpp, and the
// run's summary. No heap, no I/O: the caller passes a clock (any monotonic
// counter: nanoseconds on the host, instructions on the target) and a sink
// that sees every step. The plant is the real boat, in double; the
// controller (and its measurements) in its problem's scalar.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "sailopt/models/sailboat/channel_beat.hpp"
#include "sailopt/models/sailboat/model.hpp"
#include "sailopt/ocp/controller.hpp"
#include "sailopt/ocp/integrator.hpp"

namespace sailopt {

// SplitMix64 (Steele, Lea, Flood 2014): a seeded, portable generator, the
// same numbers on every platform.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi): the top 53 bits as a double in [0, 1).
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// The true wind over time: the paper's wind (26), 5 m/s towards -x, turned
// by a direction shift and scaled by a gust, each a sum of two sines with
// seeded periods and phases whose amplitudes add up to the limit, so that
// |shift| <= max_shift and |gust| <= max_gust at every t.
struct WindSettings {
  std::uint64_t seed = 11;
  double speed = 5.0;                   // m/s, (26)
  double max_shift = deg_to_rad(10.0);  // rad
  double max_gust = 0.2;                // relative
};

class WindField {
 public:
  explicit WindField(const WindSettings& s = {}) : s_(s) {
    SplitMix64 rng(s.seed);
    // Shifts: periods 40-90 s and 15-30 s; gusts: 8-15 s and 3-6 s.
    const double periods[4][2] = {{40.0, 90.0}, {15.0, 30.0}, {8.0, 15.0}, {3.0, 6.0}};
    for (int k = 0; k < 4; ++k) {
      omega_[k] = 2.0 * std::numbers::pi / rng.uniform(periods[k][0], periods[k][1]);
      phase_[k] = rng.uniform(0.0, 2.0 * std::numbers::pi);
    }
  }
  Wind at(double t) const {
    const double shift = s_.max_shift * (0.6 * std::sin(omega_[0] * t + phase_[0]) +
                                         0.4 * std::sin(omega_[1] * t + phase_[1]));
    const double gust = s_.max_gust * (0.6 * std::sin(omega_[2] * t + phase_[2]) +
                                       0.4 * std::sin(omega_[3] * t + phase_[3]));
    const double speed = s_.speed * (1.0 + gust);
    return {-speed * std::cos(shift), -speed * std::sin(shift)};
  }

 private:
  WindSettings s_;
  double omega_[4], phase_[4];
};

// The plant: the paper's model (4)-(20) in the wind of the field, RK4 with
// `substeps` steps per control period (at least 1; 1 is the controller's
// own model); the wind is held over each substep, at its value at the
// substep's start.
struct Plant {
  int substeps = 10;
  ModelParams params = kPaperParams;
  const WindField* wind = nullptr;

  // x over [t, t + dt] with u held; the largest |p_y| on the way (substep ends).
  [[nodiscard]] ModelStatus advance(State<double>& x, const Control<double>& u, double t, double dt,
                                    double& max_abs_py) const {
    const int n = std::max(substeps, 1);
    const double h = dt / n;
    max_abs_py = std::abs(x[kPy]);
    for (int k = 0; k < n; ++k) {
      const Wind w = wind->at(t + k * h);
      const auto f = [&](const State<double>& xs, State<double>& xdot) { return dynamics(xs, u, params, w, xdot); };
      State<double> next;
      if (const ModelStatus s = rk4<1>(f, x, h, next); s != ModelStatus::kOk) return s;
      x = next;
      max_abs_py = std::max(max_abs_py, std::abs(x[kPy]));
    }
    return ModelStatus::kOk;
  }
};

struct ClosedLoopSettings {
  static constexpr int kMaxSteps = 400;
  int steps = kMaxSteps;        // 120 s at dt = 0.3 s
  WindSettings wind{};
  int plant_substeps = 10;      // RK4 steps per period of the plant (Plant::substeps)
  // Optional seeded measurement noise (uniform, +-): positions m, velocities m/s.
  std::uint64_t noise_seed = 7;
  double noise_position = 0.0, noise_velocity = 0.0;
  // Fault injection: at these steps (-1: never) the controller sees a NaN
  // state, a state at |v| = 0, or a zero wind; the plant sails on.
  int fault_nan_step = -1, fault_zero_speed_step = -1, fault_zero_wind_step = -1;
};

// What the sink sees after each step.
struct StepRecord {
  int step;
  double t;                      // s, at the measurement
  State<double> x;               // the plant after the step
  Control<double> u;             // the control applied
  Wind wind;                     // the wind measured
  ControlStatus status;
  BeatStatus eval_status;
  SqpStatus sqp_status;
  int iterations;                // SQP iterations, both starts
  int warm_iterations;           // of the warm start alone
  bool fallback, safe;
  bool alternative;              // the controller took the problem's alternative start (a tack)
  std::uint64_t cost;            // clock ticks of the controller call(s)
  std::uint64_t feedback_cost;   // of the feedback phase only (RTI; = cost for SQP)
};

struct ClosedLoopSummary {
  int steps = 0, tacks = 0, fallbacks = 0, unsafe = 0;
  int alternatives = 0;                  // steps whose plan is the tack start's
  double distance_to_windward_m = 0.0;   // p_x made good along +x, the mean upwind direction
  double average_vmg = 0.0;              // m/s, distance / time
  double max_channel_excursion_m = 0.0;  // beyond W/2, 0 if never
  int iterations_median = 0, iterations_max = 0;
  std::uint64_t cost_median = 0, cost_max = 0;
  std::uint64_t feedback_cost_median = 0, feedback_cost_max = 0;
  std::array<int, kControlStatusCount> status_counts{};
  bool plant_failed = false;
};

namespace detail {
// The (n/2)-th smallest of v[0..n), 0-based (the upper median), by counting:
// O(n^2) compares once per run, no sort (the firmware's flash holds one
// small loop instead of std::sort for each element type).
template <class T, std::size_t kSize>
T median_of(const std::array<T, kSize>& v, int n) {
  for (int i = 0; i < n; ++i) {
    int below = 0, equal = 0;
    for (int j = 0; j < n; ++j) {
      below += v[static_cast<std::size_t>(j)] < v[static_cast<std::size_t>(i)] ? 1 : 0;
      equal += v[static_cast<std::size_t>(j)] == v[static_cast<std::size_t>(i)] ? 1 : 0;
    }
    if (below <= n / 2 && n / 2 < below + equal) return v[static_cast<std::size_t>(i)];
  }
  return T{};
}

// A tack is a change of board: v_y crossing from beyond +-kTackSpeed to
// beyond the other sign (the hysteresis keeps a wobble near 0 from counting).
struct TackCounter {
  static constexpr double kTackSpeed = 0.5;  // m/s
  int board = 0, tacks = 0;
  void add(double vy) {
    const int b = vy > kTackSpeed ? 1 : vy < -kTackSpeed ? -1 : 0;
    if (b == 0) return;
    if (board != 0 && b != board) ++tacks;
    board = b;
  }
};
}  // namespace detail

// Steady sailing, where a warm start should take at most 3 SQP
// iterations: the step `now` and the one before it on a board (|v_y| above
// kSteadySpeed after each), `before` converged, so that `now` starts from a
// converged plan, shifted.
inline constexpr double kSteadySpeed = 1.0;  // m/s
inline bool steady_step(const StepRecord& before, const StepRecord& now) {
  return std::abs(now.x[kVy]) > kSteadySpeed && std::abs(before.x[kVy]) > kSteadySpeed &&
         before.status == ControlStatus::kConverged;
}

// The distribution of the warm starts' SQP iterations over the steady steps
// of a run: counts[k] steps took k iterations (the last entry: kMax or more).
struct WarmStartCounts {
  static constexpr int kMax = 10;
  std::array<int, kMax + 1> counts{};
  int steady = 0, within_three = 0;
  void add(const StepRecord& before, const StepRecord& now) {
    if (!steady_step(before, now)) return;
    ++steady;
    within_three += now.warm_iterations <= 3 ? 1 : 0;
    ++counts[static_cast<std::size_t>(std::clamp(now.warm_iterations, 0, kMax))];
  }
};

// The measured state of the controller: the plant's state, the alpha
// applied last, the optional noise and the injected faults; rounded to the
// controller's StateVec at the end, as a sensor in that precision would.
template <class StateVec = ChannelBeatNlp::StateVec>
StateVec measure(const State<double>& x, double alpha_prev, int step, const ClosedLoopSettings& s,
                 SplitMix64& noise) {
  ChannelBeatNlp::StateVec m;
  for (int k = 0; k < kStateDim; ++k) m[k] = x[k];
  m[kAlphaPrev] = alpha_prev;
  if (s.noise_position > 0.0 || s.noise_velocity > 0.0) {
    m[kPx] += noise.uniform(-s.noise_position, s.noise_position);
    m[kPy] += noise.uniform(-s.noise_position, s.noise_position);
    m[kVx] += noise.uniform(-s.noise_velocity, s.noise_velocity);
    m[kVy] += noise.uniform(-s.noise_velocity, s.noise_velocity);
  }
  if (step == s.fault_nan_step) m[kVx] = std::numeric_limits<double>::quiet_NaN();
  if (step == s.fault_zero_speed_step) m[kVx] = m[kVy] = 0.0;
  return m.template cast<typename StateVec::Scalar>();
}

// Runs the closed loop; clock() -> std::uint64_t, sink(const StepRecord&).
// kRti controllers are prepared before the measurement with the wind
// measured one period earlier, the feedback timed on its own.
template <class Controller, class Clock, class Sink>
ClosedLoopSummary run_channel_beat(Controller& controller, const ClosedLoopSettings& s, Clock&& clock,
                                   Sink&& sink) {
  const WindField wind(s.wind);
  Plant plant;
  plant.substeps = s.plant_substeps;
  plant.wind = &wind;
  using S = typename Controller::Scalar;
  using Params = typename Controller::Params;
  const auto measured_wind = [](const Wind& w) { return Params{S(w.x), S(w.y)}; };
  const auto& task = controller.nlp().problem();
  const double dt = task.task.dt, half_width = 0.5 * task.task.width;
  const ChannelBeatNlp::StateVec start = ChannelBeat::initial_state<ChannelBeatNlp::StateVec>();
  State<double> x;
  for (int k = 0; k < kStateDim; ++k) x[k] = start[k];
  double alpha_prev = start[kAlphaPrev];
  Wind last_wind = wind.at(0.0);
  controller.reset(start.cast<S>(), measured_wind(last_wind));

  SplitMix64 noise(s.noise_seed);
  detail::TackCounter tacks;
  // Per step, for the medians: iterations and clock ticks, the ticks held in
  // 32 bits (saturated: 4.3 s at the host's nanoseconds, 4.3e9 instructions on
  // the target), half the stack of 64-bit ones. The feedback's ticks only for
  // kRti: a kSqp step is all feedback (its cost).
  constexpr bool kRti = Controller::kModeValue == ControllerMode::kRti;
  std::array<std::uint8_t, ClosedLoopSettings::kMaxSteps> iterations{};
  std::array<std::uint32_t, ClosedLoopSettings::kMaxSteps> costs{};
  std::array<std::uint32_t, kRti ? ClosedLoopSettings::kMaxSteps : 0> feedback_costs{};
  const auto ticks = [](std::uint64_t t) {
    return static_cast<std::uint32_t>(std::min<std::uint64_t>(t, std::numeric_limits<std::uint32_t>::max()));
  };
  ClosedLoopSummary sum;
  const int steps = std::min(s.steps, ClosedLoopSettings::kMaxSteps);
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const std::uint64_t t0 = clock();
    if constexpr (kRti) controller.prepare(measured_wind(last_wind));
    const std::uint64_t t1 = kRti ? clock() : t0;
    Wind w = wind.at(t);
    last_wind = w;
    if (k == s.fault_zero_wind_step) w = {0.0, 0.0};
    const auto m = measure<typename Controller::StateVec>(x, alpha_prev, k, s, noise);
    const std::uint64_t t2 = clock();
    const auto r = [&] {
      if constexpr (kRti) return controller.feedback(m, measured_wind(w));
      else return controller.step(m, measured_wind(w));
    }();
    const std::uint64_t t3 = clock();

    const Control<double> u = {r.u[kOmega], r.u[kAlpha]};
    double max_abs_py = 0.0;
    if (plant.advance(x, u, t, dt, max_abs_py) != ModelStatus::kOk) {
      sum.plant_failed = true;
      break;
    }
    alpha_prev = u[kAlpha];
    tacks.add(x[kVy]);
    sum.max_channel_excursion_m = std::max(sum.max_channel_excursion_m, max_abs_py - half_width);
    ++sum.status_counts[static_cast<int>(r.status)];
    sum.fallbacks += r.fallback ? 1 : 0;
    sum.alternatives += r.alternative ? 1 : 0;
    sum.unsafe += r.safe ? 0 : 1;
    iterations[k] = static_cast<std::uint8_t>(r.iterations);
    const std::uint64_t cost = (t1 - t0) + (t3 - t2), feedback_cost = t3 - t2;
    costs[k] = ticks(cost);
    if constexpr (kRti) feedback_costs[k] = ticks(feedback_cost);
    sink(StepRecord{k, t, x, u, w, r.status, r.eval_status, r.sqp_status, r.iterations, r.warm_iterations,
                    r.fallback, r.safe, r.alternative, cost, feedback_cost});
    sum.steps = k + 1;
  }
  sum.tacks = tacks.tacks;
  sum.distance_to_windward_m = x[kPx] - start[kPx];
  sum.average_vmg = sum.steps > 0 ? sum.distance_to_windward_m / (sum.steps * dt) : 0.0;
  sum.iterations_max = *std::max_element(iterations.begin(), iterations.begin() + std::max(sum.steps, 1));
  sum.cost_max = *std::max_element(costs.begin(), costs.begin() + std::max(sum.steps, 1));
  sum.iterations_median = detail::median_of(iterations, sum.steps);
  sum.cost_median = detail::median_of(costs, sum.steps);
  sum.feedback_cost_max = sum.cost_max;
  sum.feedback_cost_median = sum.cost_median;
  if constexpr (kRti) {
    sum.feedback_cost_max = *std::max_element(feedback_costs.begin(), feedback_costs.begin() + std::max(sum.steps, 1));
    sum.feedback_cost_median = detail::median_of(feedback_costs, sum.steps);
  }
  return sum;
}

}  // namespace sailopt
