// SPDX-License-Identifier: BSD-2-Clause
// Checks the board support the reported figures rest on: the SysTick
// instruction counter against loops of known length, the stack high-water
// mark against a frame of known size, and the %.17g formatter against glibc.
#include <cstdint>
#include <cstring>

#include "board.hpp"
#include "format.hpp"
#include "json_line.hpp"

namespace {

bool check(bool ok, const char* what) {
  board::write(ok ? "ok   " : "FAIL ");
  board::write(what);
  board::write("\n");
  return ok;
}

// Executes exactly 2 * iterations instructions (subs + bne per iteration) plus
// the constant cost of the call and the counter reads.
std::uint64_t count_loop(std::uint32_t iterations) {
  board::instruction_counter_start();
  __asm__ volatile(
      "1: subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(iterations)
      :
      : "cc");
  return board::instruction_counter_read();
}

bool counter_is_calibrated() {
  // The long loop spans several 2^24-tick SysTick wraps.
  constexpr std::uint32_t kShort = 1000;
  constexpr std::uint32_t kLong = 100'000'000;
  const std::uint64_t short_count = count_loop(kShort);
  const std::uint64_t long_count = count_loop(kLong);
  const std::int64_t difference = static_cast<std::int64_t>(long_count - short_count);
  const std::int64_t expected = 2 * std::int64_t{kLong - kShort};
  JsonLine line;
  line.integer("loop_instructions", expected).integer("counted", difference);
  line.integer("counted_short_loop", static_cast<std::int64_t>(short_count)).finish();
  // Allowed error: a tick of rounding plus the SysTick handler's few
  // instructions at each wrap (2-3 on mps2-an500, 16 on stm32f405). A wrong
  // ratio of instructions to ticks would be off by millions.
  const std::int64_t error = difference - expected;
  return check(error >= -200 && error <= 200, "instruction counter: the board's instructions per SysTick tick");
}

// Touches `kBytes` of stack in its own frame.
template <std::size_t kBytes>
[[gnu::noinline]] char use_stack() {
  volatile char buffer[kBytes];
  for (std::size_t i = 0; i < kBytes; ++i) {
    buffer[i] = static_cast<char>(i);
  }
  return buffer[0];
}

bool stack_peak_is_measured() {
  constexpr std::size_t kBytes = 4096;
  board::stack_paint();
  const std::size_t before = board::stack_peak_bytes();
  const char first = use_stack<kBytes>();
  const std::size_t after = board::stack_peak_bytes();
  JsonLine line;
  line.integer("stack_before", static_cast<std::int64_t>(before));
  line.integer("stack_after", static_cast<std::int64_t>(after)).finish();
  // The frame holds the buffer, give or take a few saved registers.
  return check(first == 0 && after >= before + kBytes - 64 && after <= before + kBytes + 64,
               "stack peak: a 4096-byte frame is seen");
}

bool g17_matches_glibc() {
  // Expected texts from glibc printf("%.17g").
  struct Case {
    double value;
    const char* text;
  };
  const Case cases[] = {
      {0.0, "0"},
      {-0.0, "-0"},
      {0.1, "0.10000000000000001"},
      {1.0 / 3.0, "0.33333333333333331"},
      {4.6432, "4.6432000000000002"},
      {-1234.5, "-1234.5"},
      {1e16, "10000000000000000"},
      {1e17, "1e+17"},
      {0.0001, "0.0001"},
      {0.00001234, "1.234e-05"},
      {1.7976931348623157e308, "1.7976931348623157e+308"},
      {2.2250738585072014e-308, "2.2250738585072014e-308"},
      {4.9406564584124654e-324, "4.9406564584124654e-324"},
      {9007199254740993.0, "9007199254740992"},
  };
  bool ok = true;
  for (const Case& c : cases) {
    const auto text = format::g17(c.value);
    if (std::strcmp(text.data(), c.text) != 0) {
      board::write(text.data());
      board::write(" != ");
      board::write(c.text);
      board::write("\n");
      ok = false;
    }
  }
  return check(ok, "%.17g formatting");
}

}  // namespace

int main() {
  bool ok = counter_is_calibrated();
  ok = stack_peak_is_measured() && ok;
  ok = g17_matches_glibc() && ok;
  board::write(ok ? "DONE\nPASS\n" : "DONE\nFAIL\n");
  return ok ? 0 : 1;
}
