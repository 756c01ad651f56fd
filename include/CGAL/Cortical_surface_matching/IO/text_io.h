// SPDX-License-Identifier: LGPL-3.0-or-later
// Per-vertex labels and scalars as text: one value per line (also one-column CSV, e.g.
// BrainSpace's lh-then-rh parcellations), gzip-compressed or not.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_TEXT_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_TEXT_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// Parses one number per line (blank lines and '#' comments skipped; a first line that is not
/// a number, e.g. a CSV header, is an error: remove it). See `read_text_scalars`.
inline std::vector<double> parse_text_scalars(const std::string& bytes, const std::string& path,
                                              const Per_vertex_options& options = {}) {
  internal::Text_tokens in(bytes, path);
  std::vector<double> values;
  while (!in.at_end(true)) {
    const std::size_t line = in.line();
    const double v = in.number("a value", true);
    if (!std::isfinite(v)) throw Io_error(path, "line " + std::to_string(line) + ": non-finite value");
    values.push_back(v);
    if (options.first_values != 0 && values.size() == options.first_values) break;
  }
  if (values.empty()) throw Io_error(path, "holds no values");
  internal::apply_per_vertex_options(values, options, path, "values");
  return values;
}

/// Reads per-vertex scalars, one number per line (".txt", ".csv" with one column; commas and
/// whitespace both separate values). `options.first_values` keeps the first n (BrainSpace CSV:
/// lh then rh), `options.expected_vertices` checks the count. Throws `Io_error` naming the line.
inline std::vector<double> read_text_scalars(const std::string& path, const Per_vertex_options& options = {}) {
  return parse_text_scalars(internal::read_file_bytes(path), path, options);
}

/// Reads per-vertex integer labels, one per line (integral floats such as "67.000000" are
/// accepted: CIVET atlas files are written so). Same options and errors as `read_text_scalars`;
/// a non-integral value is an error.
inline Labels read_text_labels(const std::string& path, const Per_vertex_options& options = {}) {
  const std::string bytes = internal::read_file_bytes(path);
  internal::Text_tokens in(bytes, path);
  Labels labels;
  while (!in.at_end(true)) {
    const std::size_t line = in.line();
    const double v = in.number("an integer label", true);
    if (v != std::floor(v) || std::abs(v) > 2147483647.0)
      throw Io_error(path, "line " + std::to_string(line) + ": " + std::to_string(v) + " is not an integer label");
    labels.values.push_back(static_cast<int>(v));
    if (options.first_values != 0 && labels.values.size() == options.first_values) break;
  }
  if (labels.values.empty()) throw Io_error(path, "holds no labels");
  internal::apply_per_vertex_options(labels.values, options, path, "labels");
  return labels;
}

/// Writes one label per line.
inline void write_text_labels(const std::string& path, const std::vector<int>& values) {
  std::string out;
  out.reserve(values.size() * 4);
  for (int v : values) {
    out += std::to_string(v);
    out += '\n';
  }
  internal::write_file_bytes(path, out);
}

/// Writes one value per line with 17 significant digits (exact round trip of doubles).
inline void write_text_scalars(const std::string& path, const std::vector<double>& values) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (double v : values) out << v << '\n';
  internal::write_file_bytes(path, out.str());
}

/// Reads a name table "index name" per line (e.g. aparc_DK_names.txt) into a label table with
/// grey colours. Throws `Io_error` on a malformed line.
inline Label_table read_label_names(const std::string& path) {
  std::istringstream in(internal::read_file_bytes(path));
  Label_table table;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::istringstream l(line);
    Label_entry e;
    if (!(l >> e.index)) throw Io_error(path, "line " + std::to_string(number) + ": expected \"index name\"");
    std::getline(l >> std::ws, e.name);
    while (!e.name.empty() && (e.name.back() == '\r' || e.name.back() == ' ')) e.name.pop_back();
    e.rgba = {{128, 128, 128, 255}};
    table.entries.push_back(e);
  }
  return table;
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
