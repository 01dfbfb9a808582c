// SPDX-License-Identifier: BSD-2-Clause
#include "json_line.hpp"

#include <cmath>

#include "board.hpp"
#include "format.hpp"

JsonLine::JsonLine() { board::write("{"); }

void JsonLine::key(const char* name) {
  board::write(first_ ? "\"" : ",\"");
  board::write(name);
  board::write("\":");
  first_ = false;
}

JsonLine& JsonLine::text(const char* name, const char* value) {
  key(name);
  board::write("\"");
  board::write(value);
  board::write("\"");
  return *this;
}

JsonLine& JsonLine::integer(const char* name, std::int64_t value) {
  key(name);
  board::write(format::integer(value).data());
  return *this;
}

JsonLine& JsonLine::number(const char* name, double value) {
  key(name);
  board::write(std::isfinite(value) ? format::g17(value).data() : "null");
  return *this;
}

JsonLine& JsonLine::begin(const char* name) {
  key(name);
  board::write("{");
  first_ = true;
  return *this;
}

JsonLine& JsonLine::end() {
  board::write("}");
  first_ = false;
  return *this;
}

void JsonLine::finish() { board::write("}\n"); }
