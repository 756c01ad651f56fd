// SPDX-License-Identifier: LGPL-3.0-or-later
// The JSON reports of the command-line tools and benchmarks: one way to turn a report into
// text and to write it, with nlohmann's JSON library (Debian's nlohmann-json3-dev).
// Tools only; the library itself never writes files.
#ifndef DEFORMABLE_SHAPES_JSON_REPORT_H
#define DEFORMABLE_SHAPES_JSON_REPORT_H

#include "Command_line.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace command_line {

// A report: its keys keep the order in which they were first set.
using Json = nlohmann::ordered_json;

// The text of a report: indented by two spaces, ending with a newline, its strings escaped.
// A number that is not finite is written as null: JSON has no NaN or infinity, strict
// parsers refuse a bare nan or inf, and null reads as "no value" in every reader of the
// reports (Python's json, CMake's string(JSON)). Bytes of a string that are not UTF-8 (a file
// name in another encoding) are written as U+FFFD instead of stopping the tool.
inline std::string json_text(const Json& report) {
  return report.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// Writes json_text(report) to `path` (replacing the file); throws Failure naming the path and
// the reason when it cannot.
inline void write_json(const std::string& path, const Json& report) {
  errno = 0;
  std::ofstream out(path);
  if (out) {
    out << json_text(report);
    out.close();
  }
  if (!out) throw Failure("cannot write " + path + (errno ? std::string(" (") + std::strerror(errno) + ")" : ""));
}

}  // namespace command_line

#endif
