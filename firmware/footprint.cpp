// SPDX-License-Identifier: BSD-2-Clause
#include "footprint.hpp"

#include <cstdint>

#include "board.hpp"
#include "json_line.hpp"

bool write_footprint(std::size_t stack_peak_bytes) {
  const std::size_t ram = board::static_ram_bytes() + stack_peak_bytes;
  const auto bytes = [](std::size_t n) { return static_cast<std::int64_t>(n); };
  JsonLine line;
  line.text("summary", "footprint")
      .integer("static_ram_bytes", bytes(board::static_ram_bytes()))
      .integer("stack_peak_bytes", bytes(stack_peak_bytes))
      .integer("ram_bytes", bytes(ram))
      .integer("ram_budget_bytes", bytes(board::ram_budget_bytes()))
      .integer("flash_bytes", bytes(board::flash_bytes()))
      .integer("part_ram_bytes", bytes(board::part_ram_bytes()))
      .integer("part_flash_bytes", bytes(board::part_flash_bytes()));
  line.finish();
  const bool ok = ram <= board::ram_budget_bytes();
  if (!ok) board::write("RAM budget exceeded\n");
  return ok;
}
