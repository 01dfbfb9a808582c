// SPDX-License-Identifier: BSD-2-Clause
// The C API's controller family (sailopt.h): the channel beat's controller
// (ocp/controller.hpp, models/sailboat/channel_beat.hpp) in either mode, in
// the caller's storage. The handle holds the one mode's controller, the
// measurement the caller set and the last control. No heap, no exceptions.
#include <array>
#include <cmath>
#include <new>

#include "instance.hpp"
#include "sailopt/models/sailboat/channel_beat.hpp"
#include "sailopt/ocp/controller.hpp"

namespace sailopt::capi {

using SqpController = Controller<ChannelBeat, ControllerMode::kSqp>;
using RtiController = Controller<ChannelBeat, ControllerMode::kRti>;

static_assert(SAILOPT_CONTROLLER_N == ChannelBeat::kN && SAILOPT_CONTROLLER_NX == ChannelBeat::kNx &&
              SAILOPT_CONTROLLER_NU == ChannelBeat::kNu);
static_assert(kOmega == 0 && kAlpha == 1 && kSlack == 2, "the header's control layout");
static_assert(SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS == ControllerSettings{}.max_iterations);
static_assert(SAILOPT_CONTROL_CONVERGED == static_cast<int>(ControlStatus::kConverged));
static_assert(SAILOPT_CONTROL_ITERATION_CAP == static_cast<int>(ControlStatus::kIterationCap));
static_assert(SAILOPT_CONTROL_RTI_STEP == static_cast<int>(ControlStatus::kRtiStep));
static_assert(SAILOPT_CONTROL_BAD_MEASUREMENT == static_cast<int>(ControlStatus::kBadMeasurement));
static_assert(SAILOPT_CONTROL_MODEL_FAILURE == static_cast<int>(ControlStatus::kModelFailure));
static_assert(SAILOPT_CONTROL_SOLVER_FAILURE == static_cast<int>(ControlStatus::kSolverFailure));
static_assert(SAILOPT_CONTROL_SOLVER_FAILURE + 1 == kControlStatusCount);
// BeatStatus is ModelStatus and kNoWind: sailopt_model_status_string (status.cpp) names it.
static_assert(SAILOPT_MODEL_OK == static_cast<int>(BeatStatus::kOk));
static_assert(SAILOPT_MODEL_ZERO_BOAT_SPEED == static_cast<int>(BeatStatus::kZeroBoatSpeed));
static_assert(SAILOPT_MODEL_ZERO_APPARENT_WIND == static_cast<int>(BeatStatus::kZeroApparentWind));
static_assert(SAILOPT_MODEL_NON_FINITE == static_cast<int>(BeatStatus::kNonFinite));
static_assert(SAILOPT_MODEL_NO_WIND == static_cast<int>(BeatStatus::kNoWind));

// The one mode's controller, made by the handle's constructor and never
// destroyed (there is no deinit: the storage is the caller's).
union Engine {
  Engine() {}
  ~Engine() {}
  SqpController sqp;
  RtiController rti;
};

}  // namespace sailopt::capi

struct sailopt_controller {
  static constexpr std::uint32_t kMagic = 0x5A11C7A1u;  // no problem family's (instance.hpp)
  using StateVec = sailopt::ChannelBeatNlp::StateVec;
  using Plan = sailopt::Plan<sailopt::ChannelBeatNlp>;

  sailopt_controller(sailopt_controller_mode m, int max_iterations) : mode(m) {
    const sailopt::ChannelBeat task{};
    sailopt::ControllerSettings s;
    s.max_iterations = max_iterations;
    if (mode == SAILOPT_CONTROLLER_RTI) {
      new (&engine.rti) sailopt::capi::RtiController(task, s);
    } else {
      new (&engine.sqp) sailopt::capi::SqpController(task, s);
    }
    wind = {task.params.wind_x, task.params.wind_y};  // the task's default, (26)
  }
  // f(the controller of this handle's mode); f's result for both the same type.
  template <class F>
  decltype(auto) visit(F&& f) {
    if (mode == SAILOPT_CONTROLLER_RTI) return f(engine.rti);
    return f(engine.sqp);
  }
  const Plan& plan() const { return mode == SAILOPT_CONTROLLER_RTI ? engine.rti.plan() : engine.sqp.plan(); }

  std::uint32_t magic = kMagic;
  sailopt_controller_mode mode;
  sailopt::capi::Engine engine;
  StateVec x0 = StateVec::Zero();  // the measured state, if has_state
  sailopt::Values<double, 2> wind{};
  bool has_state = false;
  bool has_plan = false;   // made from x0 since init or the C reset: has_state holds
  bool prepared = false;   // RTI: prepare called since the last control
  bool has_control = false;
  sailopt_control control{};
};

namespace sailopt::capi::mpc {
namespace {

using Handle = sailopt_controller;

sailopt_status init(void* storage, std::size_t bytes, sailopt_controller_mode mode, int max_iterations,
                    Handle** handle) {
  if (storage == nullptr || handle == nullptr) return SAILOPT_ERROR_NULL;
  if (bytes < sizeof(Handle)) return SAILOPT_ERROR_BUFFER_TOO_SMALL;
  if (!aligned(storage, SAILOPT_STORAGE_ALIGN)) return SAILOPT_ERROR_MISALIGNED;
  if (mode != SAILOPT_CONTROLLER_SQP && mode != SAILOPT_CONTROLLER_RTI) return SAILOPT_ERROR_BAD_VALUE;
  if (max_iterations < 1) return SAILOPT_ERROR_BAD_VALUE;
  *handle = new (storage) Handle(mode, max_iterations);
  return SAILOPT_OK;
}

// The measurement is taken as given: the controller checks it (a fallback).
sailopt_status set_wind(Handle* h, double wind_x, double wind_y) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  h->wind = {wind_x, wind_y};
  return SAILOPT_OK;
}

sailopt_status set_state(Handle* h, const double* state, std::size_t n) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (state == nullptr) return SAILOPT_ERROR_NULL;
  if (const sailopt_status s = check_count(n, SAILOPT_CONTROLLER_NX); s != SAILOPT_OK) return s;
  for (int k = 0; k < SAILOPT_CONTROLLER_NX; ++k) h->x0[k] = state[k];
  h->has_state = true;
  return SAILOPT_OK;
}

// The first control period after init or reset: the cold plan from x0.
void start_plan(Handle* h) {
  if (h->has_plan) return;
  h->visit([h](auto& c) { c.reset(h->x0, h->wind); });
  h->has_plan = true;
}

void record(Handle* h, const ControlResult<ChannelBeatNlp>& r) {
  sailopt_control& o = h->control;
  o.status = static_cast<sailopt_control_status>(r.status);
  o.sqp_status = static_cast<sailopt_status>(r.sqp_status);
  o.qp_status = static_cast<sailopt_qp_status>(r.qp_status);
  o.model_status = static_cast<sailopt_model_status>(r.eval_status);
  o.control[0] = r.u[kOmega];
  o.control[1] = r.u[kAlpha];
  o.slack = r.u[kSlack];
  o.safe = r.safe ? 1 : 0;
  o.fallback = r.fallback ? 1 : 0;
  o.iterations = r.iterations;
  o.stationarity = r.kkt.stationarity;
  o.feasibility = r.kkt.feasibility;
  o.complementarity = r.kkt.complementarity;
  h->has_control = true;
  h->prepared = false;
}

sailopt_status step(Handle* h) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (!h->has_state) return SAILOPT_ERROR_NO_MEASUREMENT;
  start_plan(h);
  record(h, h->visit([h](auto& c) { return c.step(h->x0, h->wind); }));
  return SAILOPT_OK;
}

sailopt_status check_rti(const Handle* h) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  return h->mode == SAILOPT_CONTROLLER_RTI ? SAILOPT_OK : SAILOPT_ERROR_WRONG_MODE;
}

sailopt_status prepare(Handle* h) {
  if (const sailopt_status s = check_rti(h); s != SAILOPT_OK) return s;
  if (!h->has_state) return SAILOPT_ERROR_NO_MEASUREMENT;  // for the first plan
  start_plan(h);
  h->engine.rti.prepare(h->wind);
  h->prepared = true;
  return SAILOPT_OK;
}

sailopt_status feedback(Handle* h) {
  if (const sailopt_status s = check_rti(h); s != SAILOPT_OK) return s;
  if (!h->prepared) return SAILOPT_ERROR_NOT_PREPARED;  // prepare needed a state
  record(h, h->engine.rti.feedback(h->x0, h->wind));
  return SAILOPT_OK;
}

sailopt_status reset(Handle* h) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  h->has_plan = h->prepared = false;
  return SAILOPT_OK;
}

sailopt_status reset_to(Handle* h, const double* states, std::size_t n_states, const double* controls,
                        std::size_t n_controls) {
  using Nlp = ChannelBeatNlp;
  constexpr std::size_t kStateValues = (Nlp::kN + 1) * Nlp::kNx, kControlValues = Nlp::kN * Nlp::kNu;
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (states == nullptr || controls == nullptr) return SAILOPT_ERROR_NULL;
  if (const sailopt_status s = check_count(n_states, kStateValues); s != SAILOPT_OK) return s;
  if (const sailopt_status s = check_count(n_controls, kControlValues); s != SAILOPT_OK) return s;
  if (!h->has_state) return SAILOPT_ERROR_NO_MEASUREMENT;  // node 0 is the measurement
  for (std::size_t i = 0; i < kStateValues; ++i)
    if (!std::isfinite(states[i])) return SAILOPT_ERROR_BAD_VALUE;
  for (std::size_t i = 0; i < kControlValues; ++i)
    if (!std::isfinite(controls[i])) return SAILOPT_ERROR_BAD_VALUE;
  std::array<Nlp::StateVec, Nlp::kN + 1> xs;
  std::array<Nlp::ControlVec, Nlp::kN> us;
  for (int i = 0; i <= Nlp::kN; ++i) xs[i] = Eigen::Map<const Nlp::StateVec>(states + i * Nlp::kNx);
  for (int i = 0; i < Nlp::kN; ++i) us[i] = Eigen::Map<const Nlp::ControlVec>(controls + i * Nlp::kNu);
  h->visit([&](auto& c) { c.reset(h->x0, h->wind, xs, us); });
  h->has_plan = true;
  h->prepared = false;
  return SAILOPT_OK;
}

sailopt_status result(const Handle* h, sailopt_control* out) {
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (out == nullptr) return SAILOPT_ERROR_NULL;
  if (!h->has_control) return SAILOPT_ERROR_NO_RESULT;
  *out = h->control;
  return SAILOPT_OK;
}

// Node i's state (kStates) or interval i's control of the plan, row-major.
template <bool kStates>
sailopt_status plan(const Handle* h, double* out, std::size_t capacity) {
  using Nlp = ChannelBeatNlp;
  if (const sailopt_status s = check(h); s != SAILOPT_OK) return s;
  if (out == nullptr) return SAILOPT_ERROR_NULL;
  constexpr int kRows = kStates ? Nlp::kN + 1 : Nlp::kN;
  constexpr int kCols = kStates ? Nlp::kNx : Nlp::kNu;
  if (capacity < static_cast<std::size_t>(kRows * kCols)) return SAILOPT_ERROR_BUFFER_TOO_SMALL;
  if (!h->has_plan) return SAILOPT_ERROR_NO_RESULT;
  const auto& x = h->plan().x;
  for (int i = 0; i < kRows; ++i) {
    for (int k = 0; k < kCols; ++k) out[i * kCols + k] = x[kStates ? Nlp::state_index(i, k) : Nlp::control_index(i, k)];
  }
  return SAILOPT_OK;
}

}  // namespace
}  // namespace sailopt::capi::mpc

// Enough storage, within 512 bytes (the header rounds sizeof up to 256 bytes).
static_assert(sizeof(sailopt_controller) <= SAILOPT_CONTROLLER_STORAGE_BYTES,
              "raise SAILOPT_CONTROLLER_STORAGE_BYTES in sailopt.h");
static_assert(SAILOPT_CONTROLLER_STORAGE_BYTES - sizeof(sailopt_controller) < 512,
              "lower SAILOPT_CONTROLLER_STORAGE_BYTES in sailopt.h");
static_assert(alignof(sailopt_controller) <= SAILOPT_STORAGE_ALIGN, "raise SAILOPT_STORAGE_ALIGN");

extern "C" {

const char* sailopt_control_status_string(sailopt_control_status status) {
  const int code = static_cast<int>(status);
  if (code < SAILOPT_CONTROL_CONVERGED || code > SAILOPT_CONTROL_SOLVER_FAILURE) return "unknown";
  return sailopt::to_string(static_cast<sailopt::ControlStatus>(code));
}

sailopt_status sailopt_controller_init(void* storage, size_t storage_bytes, sailopt_controller_mode mode,
                                       int max_iterations, sailopt_controller** handle) {
  return sailopt::capi::mpc::init(storage, storage_bytes, mode, max_iterations, handle);
}
sailopt_status sailopt_controller_set_wind(sailopt_controller* h, double wind_x, double wind_y) {
  return sailopt::capi::mpc::set_wind(h, wind_x, wind_y);
}
sailopt_status sailopt_controller_set_state(sailopt_controller* h, const double* state, size_t n_state) {
  return sailopt::capi::mpc::set_state(h, state, n_state);
}
sailopt_status sailopt_controller_step(sailopt_controller* h) { return sailopt::capi::mpc::step(h); }
sailopt_status sailopt_controller_prepare(sailopt_controller* h) { return sailopt::capi::mpc::prepare(h); }
sailopt_status sailopt_controller_feedback(sailopt_controller* h) { return sailopt::capi::mpc::feedback(h); }
sailopt_status sailopt_controller_reset(sailopt_controller* h) { return sailopt::capi::mpc::reset(h); }
sailopt_status sailopt_controller_reset_to(sailopt_controller* h, const double* states, size_t n_states,
                                           const double* controls, size_t n_controls) {
  return sailopt::capi::mpc::reset_to(h, states, n_states, controls, n_controls);
}
sailopt_status sailopt_controller_result(const sailopt_controller* h, sailopt_control* control) {
  return sailopt::capi::mpc::result(h, control);
}
sailopt_status sailopt_controller_states(const sailopt_controller* h, double* states, size_t capacity) {
  return sailopt::capi::mpc::plan<true>(h, states, capacity);
}
sailopt_status sailopt_controller_controls(const sailopt_controller* h, double* controls, size_t capacity) {
  return sailopt::capi::mpc::plan<false>(h, controls, capacity);
}

}  // extern "C"
