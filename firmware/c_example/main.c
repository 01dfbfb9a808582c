/* SPDX-License-Identifier: BSD-2-Clause */
/* A firmware image written in C against the C API (sailopt.h): solves the
 * paper's close-hauled and tack10 problems from the paper's guesses, then
 * runs the channel beat's controller a few control periods in SQP and in
 * RTI mode. One JSON line per solve and per control period (the keys of the
 * C++ images' lines, with the C API's status names), then DONE and PASS or
 * FAIL. Same board, linker script and link-time heap ban as the C++ image.
 *
 * The storage is one static arena in .bss, sized for the largest handle
 * (the controller's) and reused by each handle in turn: the stack then only
 * holds the solver's own frames (the image's stack, firmware/CMakeLists.txt). */
#include <stdint.h>
#include <string.h>

#include "board_c.h"
#include "sailopt.h"

typedef struct {
  const char* scenario;
  int intervals;
  sailopt_status status;
  sailopt_result result;
} outcome;

static void write_number(const char* key, double value) {
  board_write(",\"");
  board_write(key);
  board_write("\":");
  board_write_double(value);
}

static void write_integer(const char* key, int64_t value) {
  board_write(",\"");
  board_write(key);
  board_write("\":");
  board_write_integer(value);
}

static void report(const outcome* o, uint64_t instructions, size_t stack_peak) {
  board_write("{\"scenario\":\"");
  board_write(o->scenario);
  board_write("\",\"api\":\"c\",\"status\":\"");
  board_write(sailopt_status_string(o->status));
  board_write("\"");
  if (o->status == SAILOPT_EVALUATION_FAILURE) {
    board_write(",\"model_status\":\"");
    board_write(sailopt_model_status_string(o->result.model_status));
    board_write("\"");
  }
  write_integer("N", o->intervals);
  write_integer("iterations", o->result.iterations);
  write_number("objective", o->result.objective);
  write_number("vmg", o->result.vmg);
  write_number("stationarity", o->result.stationarity);
  write_number("feasibility", o->result.feasibility);
  write_number("complementarity", o->result.complementarity);
  write_integer("instructions", (int64_t)instructions);
  write_integer("stack_peak_bytes", (int64_t)stack_peak);
  board_write("}\n");
}

static union {
  _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char close_hauled[SAILOPT_CLOSE_HAULED_STORAGE_BYTES];
  unsigned char tack10[SAILOPT_TACK10_STORAGE_BYTES];
  unsigned char controller[SAILOPT_CONTROLLER_STORAGE_BYTES];
} arena;

static void solve_close_hauled(outcome* o) {
  sailopt_close_hauled* h;
  o->scenario = "close-hauled";
  o->intervals = SAILOPT_CLOSE_HAULED_N;
  o->status = sailopt_close_hauled_init(arena.close_hauled, sizeof arena.close_hauled, &h);
  if (o->status != SAILOPT_OK) return;
  o->status = sailopt_close_hauled_solve(h);
  if (sailopt_close_hauled_result(h, &o->result) != SAILOPT_OK) o->status = SAILOPT_ERROR_NO_RESULT;
}

static void solve_tack10(outcome* o) {
  sailopt_tack10* h;
  o->scenario = "tack10";
  o->intervals = SAILOPT_TACK10_N;
  o->status = sailopt_tack10_init(arena.tack10, sizeof arena.tack10, &h);
  if (o->status != SAILOPT_OK) return;
  o->status = sailopt_tack10_solve(h);
  if (sailopt_tack10_result(h, &o->result) != SAILOPT_OK) o->status = SAILOPT_ERROR_NO_RESULT;
}

/* The deepest stack of all solves and periods, for the footprint line. */
static size_t deepest_stack;

static int stack_ok(size_t stack_peak) {
  const int ok = stack_peak < board_stack_size_bytes();
  if (stack_peak > deepest_stack) deepest_stack = stack_peak;
  if (!ok) board_write("stack overflow\n");
  return ok;
}

/* One measured solve; it passes if solved and the stack did not overflow. */
static int run(void (*solve)(outcome*)) {
  outcome o = {0};
  board_stack_paint();
  board_instruction_counter_start();
  solve(&o);
  const uint64_t instructions = board_instruction_counter_read();
  const size_t stack_peak = board_stack_peak_bytes();
  report(&o, instructions, stack_peak);
  return stack_ok(stack_peak) && o.status == SAILOPT_OK;
}

/* The controller, a few periods from the task's start (channel_beat.hpp:
 * close-hauled on starboard at the centre line, the paper's wind (26)). The
 * plant here is the controller's own prediction, node 0 of its plan; a
 * firmware would read its sensors. */
enum { kPeriods = 4 };
static const double kDeg = 3.14159265358979323846 / 180.0;

typedef struct {
  const char* mode;
  int step;
  sailopt_status call;
  sailopt_control control;
  uint64_t instructions, feedback_instructions;
} period;

static void report_period(const period* p, size_t stack_peak) {
  board_write("{\"scenario\":\"controller\",\"api\":\"c\",\"mode\":\"");
  board_write(p->mode);
  board_write("\"");
  write_integer("step", p->step);
  board_write(",\"status\":\"");
  board_write(p->call == SAILOPT_OK ? sailopt_control_status_string(p->control.status)
                                    : sailopt_status_string(p->call));
  board_write("\"");
  write_integer("iterations", p->control.iterations);
  write_number("omega", p->control.control[0]);
  write_number("alpha", p->control.control[1]);
  write_integer("fallback", p->control.fallback);
  write_integer("safe", p->control.safe);
  write_integer("instructions", (int64_t)p->instructions);
  write_integer("feedback_instructions", (int64_t)p->feedback_instructions);
  write_integer("stack_peak_bytes", (int64_t)stack_peak);
  board_write("}\n");
}

/* One control period: SQP mode steps; RTI prepares before the measurement,
 * and its feedback is timed on its own. */
static void control_period(sailopt_controller* h, sailopt_controller_mode mode, const double* state, period* p) {
  uint64_t measured;
  board_instruction_counter_start();
  p->call = mode == SAILOPT_CONTROLLER_RTI ? sailopt_controller_prepare(h) : SAILOPT_OK;
  measured = board_instruction_counter_read();
  if (p->call == SAILOPT_OK) p->call = sailopt_controller_set_state(h, state, SAILOPT_CONTROLLER_NX);
  if (p->call == SAILOPT_OK) {
    p->call = mode == SAILOPT_CONTROLLER_RTI ? sailopt_controller_feedback(h) : sailopt_controller_step(h);
  }
  p->instructions = board_instruction_counter_read();
  p->feedback_instructions = p->instructions - measured;
  if (p->call == SAILOPT_OK) p->call = sailopt_controller_result(h, &p->control);
}

/* kPeriods periods; each passes with a control that is no fallback and
 * safe, the next measurement the plan's node 0, and no stack overflow. */
static int run_controller(sailopt_controller_mode mode, const char* name) {
  double state[SAILOPT_CONTROLLER_NX] = {-0.3922 * kDeg, 0.0, 0.0, 4.6432, 3.8115, 9.6073 * kDeg};
  double plan[(SAILOPT_CONTROLLER_N + 1) * SAILOPT_CONTROLLER_NX];
  sailopt_controller* h;
  int ok = sailopt_controller_init(arena.controller, sizeof arena.controller, mode,
                                   SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS, &h) == SAILOPT_OK &&
           sailopt_controller_set_wind(h, -5.0, 0.0) == SAILOPT_OK &&
           sailopt_controller_set_state(h, state, SAILOPT_CONTROLLER_NX) == SAILOPT_OK; /* RTI's first plan */
  int k;
  for (k = 0; ok && k < kPeriods; ++k) {
    period p = {0};
    size_t stack_peak;
    p.mode = name;
    p.step = k;
    board_stack_paint();
    control_period(h, mode, state, &p);
    stack_peak = board_stack_peak_bytes();
    report_period(&p, stack_peak);
    ok = stack_ok(stack_peak) && p.call == SAILOPT_OK && !p.control.fallback && p.control.safe &&
         sailopt_controller_states(h, plan, sizeof plan / sizeof plan[0]) == SAILOPT_OK;
    if (ok) memcpy(state, plan, sizeof state);
  }
  return ok;
}

int main(void) {
  const int close_hauled_ok = run(solve_close_hauled);
  const int tack10_ok = run(solve_tack10);
  const int sqp_ok = run_controller(SAILOPT_CONTROLLER_SQP, "sqp");
  const int rti_ok = run_controller(SAILOPT_CONTROLLER_RTI, "rti");
  const int footprint_ok = board_write_footprint(deepest_stack);
  const int ok = close_hauled_ok && tack10_ok && sqp_ok && rti_ok && footprint_ok;
  board_write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
