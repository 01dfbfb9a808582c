// SPDX-License-Identifier: BSD-2-Clause
// One JSON object on one console line, written field by field:
//   JsonLine line;
//   line.text("scenario", "tack7").integer("iterations", 49);
//   line.begin("kkt").number("stationarity", 1e-9).end();
//   line.finish();  // "}\n"
// Keys and text values are written as given: they must not need escaping.
#pragma once

#include <cstdint>

class JsonLine {
 public:
  JsonLine();
  JsonLine& text(const char* name, const char* value);
  JsonLine& integer(const char* name, std::int64_t value);
  // %.17g, so the host reads back the same double; NaN and infinities, which
  // JSON cannot express, are written as null.
  JsonLine& number(const char* name, double value);
  JsonLine& begin(const char* name);  // a nested object, closed by end()
  JsonLine& end();
  void finish();

 private:
  void key(const char* name);
  bool first_ = true;  // no comma before the next key
};
