// SPDX-License-Identifier: BSD-2-Clause
// A firmware image run in QEMU (cross/qemu-run.sh, SAILOPT_QEMU_RUNNER), for
// the tests that compare its output with the host's: its lines, and the
// values of a JSON line's keys.
#pragma once

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace firmware_output {

// The image's output, line by line (newlines kept); the test fails unless
// the image exits with 0, which it does only after PASS.
inline std::vector<std::string> run(const std::string& elf, int timeout_s = 120) {
  const std::string command =
      "SAILOPT_QEMU_TIMEOUT=" + std::to_string(timeout_s) + " " + SAILOPT_QEMU_RUNNER + " " + elf;
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::vector<std::string> lines;
  std::string line;
  char buffer[1024];
  while (std::fgets(buffer, sizeof buffer, pipe)) {  // a line longer than the buffer comes in pieces
    line += buffer;
    if (line.back() == '\n') {
      lines.push_back(line);
      line.clear();
    }
  }
  if (!line.empty()) lines.push_back(line);
  REQUIRE(pclose(pipe) == 0);
  return lines;
}

// The lines that start with `prefix`, e.g. {"step".
inline std::vector<std::string> starting(const std::vector<std::string>& lines, const std::string& prefix) {
  std::vector<std::string> found;
  for (const std::string& l : lines)
    if (l.rfind(prefix, 0) == 0) found.push_back(l);
  return found;
}

// The first line that starts with `prefix`; the test fails if there is none.
inline std::string first(const std::vector<std::string>& lines, const std::string& prefix) {
  const auto found = starting(lines, prefix);
  REQUIRE(!found.empty());
  return found.front();
}

// The text of the value of `key` in a JSON line: a number, or a string with
// its quotes. The test fails if the line has no such key.
inline std::string field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  const std::size_t begin = at + key.size() + 3;
  return line.substr(begin, line.find_first_of(",}", begin) - begin);
}
inline double number(const std::string& line, const std::string& key) {
  return std::strtod(field(line, key).c_str(), nullptr);
}

}  // namespace firmware_output
