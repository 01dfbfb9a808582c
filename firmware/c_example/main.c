/* A firmware image written in C against the C API (sailopt.h): solves the
 * paper's close-hauled and tack10 problems from the paper's guesses, one
 * JSON line each (the keys of the C++ image's lines, with the C API's status
 * names), then DONE and PASS or FAIL. Same board, linker script and
 * link-time heap ban as the C++ image.
 *
 * The storage lives in each solve's stack frame: the link's RAM check keeps
 * .data + .bss within SAILOPT_FW_RAM_BUDGET_BYTES - SAILOPT_FW_STACK_BYTES
 * (16 KiB), less than tack10's storage; the stack is reused by each solve. */
#include <stdint.h>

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

/* noinline: the storage's frame is this call's, between the counter reads. */
static __attribute__((noinline)) void solve_close_hauled(outcome* o) {
  _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char storage[SAILOPT_CLOSE_HAULED_STORAGE_BYTES];
  sailopt_close_hauled* h;
  o->scenario = "close-hauled";
  o->intervals = SAILOPT_CLOSE_HAULED_N;
  o->status = sailopt_close_hauled_init(storage, sizeof storage, &h);
  if (o->status != SAILOPT_OK) return;
  o->status = sailopt_close_hauled_solve(h);
  if (sailopt_close_hauled_result(h, &o->result) != SAILOPT_OK) o->status = SAILOPT_ERROR_NO_RESULT;
}

static __attribute__((noinline)) void solve_tack10(outcome* o) {
  _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char storage[SAILOPT_TACK10_STORAGE_BYTES];
  sailopt_tack10* h;
  o->scenario = "tack10";
  o->intervals = SAILOPT_TACK10_N;
  o->status = sailopt_tack10_init(storage, sizeof storage, &h);
  if (o->status != SAILOPT_OK) return;
  o->status = sailopt_tack10_solve(h);
  if (sailopt_tack10_result(h, &o->result) != SAILOPT_OK) o->status = SAILOPT_ERROR_NO_RESULT;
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
  const int stack_ok = stack_peak < board_stack_size_bytes();
  if (!stack_ok) board_write("stack overflow\n");
  return o.status == SAILOPT_OK && stack_ok;
}

int main(void) {
  const int close_hauled_ok = run(solve_close_hauled);
  const int tack10_ok = run(solve_tack10);
  const int ok = close_hauled_ok && tack10_ok;
  board_write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
