// SPDX-License-Identifier: LGPL-3.0-or-later
// Readers of the small text files that tools and users hand to the matching algorithms: per-
// vertex part labels, vertex-pair landmarks, part trees and vertex curves. CGAL reads none of
// these formats. Every reader checks what it can without the meshes (syntax, integer range,
// duplicates) and, given the vertex counts, the ranges; its errors name the file, the line
// and the problem. The parsers work on the file's bytes (`parse_*`, also what the fuzz target
// drives); `read_*` add the file. They never allocate more than a constant per input byte.
#ifndef CGAL_SURFACE_MESH_MATCHING_IO_VERTEX_FILES_H
#define CGAL_SURFACE_MESH_MATCHING_IO_VERTEX_FILES_H

#include <CGAL/Deformable_shape_analysis/Invalid_input.h>

#include <Eigen/Core>

#include <charconv>
#include <climits>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace IO {

/// A text file that does not hold what its format says. `what()` is "FILE: line N: problem"
/// (or "FILE: problem" for the whole file).
struct File_error : Deformable_shape_analysis::Invalid_input {
  File_error(const std::string& file, const std::string& problem)
      : Invalid_input(file + ": " + problem) {}
  File_error(const std::string& file, std::size_t line, const std::string& problem)
      : Invalid_input(file + ": line " + std::to_string(line) + ": " + problem) {}
};

/// One non-blank, non-comment line: its 1-based number in the file and its words.
struct Text_line {
  std::size_t number = 0;
  std::vector<std::string> words;
};

/// A template vertex and the vertex of the other mesh it corresponds to.
using Vertex_pair = std::pair<int, int>;

/// (child label, parent label) pairs, as `Surface_mesh_flows::Part_segmentation::Tree`.
using Part_tree = std::vector<std::pair<int, int>>;

/// One curve of a curve file: vertex indices, or (with `xyz` lines allowed) points.
struct Curve_line {
  std::vector<int> vertices;  ///< empty when the line gave points
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points;  ///< 0 rows when the line gave vertices
};

namespace internal {

// Whitespace-separated words of each line; blank lines and lines starting with '#' skipped.
inline std::vector<Text_line> text_lines(const std::string& bytes) {
  std::vector<Text_line> lines;
  std::size_t number = 0, begin = 0;
  while (begin < bytes.size()) {
    std::size_t end = bytes.find('\n', begin);
    if (end == std::string::npos) end = bytes.size();
    ++number;
    Text_line line;
    line.number = number;
    std::size_t i = begin;
    while (i < end) {
      while (i < end && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < end && bytes[j] != ' ' && bytes[j] != '\t' && bytes[j] != '\r') ++j;
      if (j > i) line.words.emplace_back(bytes, i, j - i);
      i = j;
    }
    if (!line.words.empty() && line.words.front()[0] != '#') lines.push_back(std::move(line));
    begin = end + 1;
  }
  return lines;
}

// A word shown in a message: at most 40 bytes, non-printable bytes as '?'.
inline std::string quoted(const std::string& word) {
  std::string s = word.substr(0, 40);
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (word.size() > 40 ? "...'" : "'");
}

inline int integer(const std::string& word, const std::string& file, std::size_t line) {
  const char* first = word.data() + (word.size() > 1 && word[0] == '+' ? 1 : 0);
  long long v = 0;
  const auto [end, ec] = std::from_chars(first, word.data() + word.size(), v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == word.data() + word.size() &&
                                               (v < INT_MIN || v > INT_MAX)))
    throw File_error(file, line, quoted(word) + " is out of the range of integers");
  if (ec != std::errc() || end != word.data() + word.size())
    throw File_error(file, line, quoted(word) + " is not an integer");
  return static_cast<int>(v);
}

inline double number(const std::string& word, const std::string& file, std::size_t line) {
  const char* first = word.data() + (word.size() > 1 && word[0] == '+' ? 1 : 0);
  double v = 0;
  const auto [end, ec] = std::from_chars(first, word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size() || !std::isfinite(v))
    throw File_error(file, line, quoted(word) + " is not a finite number");
  return v;
}

// Checks that `v` indexes one of `count` vertices of `mesh` (count 0: not checked).
inline void check_vertex(int v, std::size_t count, const std::string& mesh, const std::string& file,
                         std::size_t line) {
  if (count != 0 && (v < 0 || static_cast<std::size_t>(v) >= count))
    throw File_error(file, line, "vertex " + std::to_string(v) + " does not exist (the " + mesh + " has " +
                                     std::to_string(count) + " vertices)");
}

}  // namespace internal

/// The whole content of `path`. Throws `File_error` when it cannot be opened.
inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw File_error(path, "cannot open");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Per-vertex part labels: one integer per line, in vertex order; exactly `vertices` of them
/// (0: any positive number). Throws `File_error` on a line that is not one integer, on an
/// integer beyond `int`, and on a count that differs from `vertices`.
inline std::vector<int> parse_vertex_labels(const std::string& bytes, const std::string& file,
                                            std::size_t vertices = 0) {
  std::vector<int> labels;
  for (const Text_line& line : internal::text_lines(bytes)) {
    if (line.words.size() != 1)
      throw File_error(file, line.number, "expected one integer label, got " + std::to_string(line.words.size()) +
                                              " words");
    labels.push_back(internal::integer(line.words[0], file, line.number));
  }
  if (labels.empty()) throw File_error(file, "holds no labels");
  if (vertices != 0 && labels.size() != vertices)
    throw File_error(file, std::to_string(labels.size()) + " labels for a template of " + std::to_string(vertices) +
                               " vertices (one label per vertex, in vertex order)");
  return labels;
}

inline std::vector<int> read_vertex_labels(const std::string& path, std::size_t vertices = 0) {
  return parse_vertex_labels(read_text_file(path), path, vertices);
}

/// Landmarks: "template_vertex other_vertex" per line, each index in range when the counts are
/// given (0: not checked), no template vertex twice (it cannot go to two places). Throws
/// `File_error` naming the line.
inline std::vector<Vertex_pair> parse_vertex_pairs(const std::string& bytes, const std::string& file,
                                                   std::size_t template_vertices = 0,
                                                   std::size_t other_vertices = 0,
                                                   const std::string& other_name = "target") {
  std::vector<Vertex_pair> pairs;
  std::map<int, std::size_t> line_of;
  for (const Text_line& line : internal::text_lines(bytes)) {
    if (line.words.size() != 2)
      throw File_error(file, line.number, "expected 'template_vertex " + other_name + "_vertex', got " +
                                              std::to_string(line.words.size()) + " words");
    const int a = internal::integer(line.words[0], file, line.number);
    const int b = internal::integer(line.words[1], file, line.number);
    internal::check_vertex(a, template_vertices, "template", file, line.number);
    internal::check_vertex(b, other_vertices, other_name, file, line.number);
    const auto [it, inserted] = line_of.emplace(a, line.number);
    if (!inserted)
      throw File_error(file, line.number, "template vertex " + std::to_string(a) + " already has a landmark (line " +
                                              std::to_string(it->second) + ")");
    pairs.emplace_back(a, b);
  }
  if (pairs.empty()) throw File_error(file, "holds no landmarks");
  return pairs;
}

inline std::vector<Vertex_pair> read_vertex_pairs(const std::string& path, std::size_t template_vertices = 0,
                                                  std::size_t other_vertices = 0,
                                                  const std::string& other_name = "target") {
  return parse_vertex_pairs(read_text_file(path), path, template_vertices, other_vertices, other_name);
}

/// A part tree: "child_label parent_label" per line; a part is not its own parent and has one
/// parent. Whether the labels exist and form one tree is checked by `Part_segmentation`.
inline Part_tree parse_part_tree(const std::string& bytes, const std::string& file) {
  Part_tree tree;
  std::map<int, std::size_t> line_of;
  for (const Text_line& line : internal::text_lines(bytes)) {
    if (line.words.size() != 2)
      throw File_error(file, line.number, "expected 'child_label parent_label', got " +
                                              std::to_string(line.words.size()) + " words");
    const int child = internal::integer(line.words[0], file, line.number);
    const int parent = internal::integer(line.words[1], file, line.number);
    if (child == parent) throw File_error(file, line.number, "part " + std::to_string(child) + " is its own parent");
    const auto [it, inserted] = line_of.emplace(child, line.number);
    if (!inserted)
      throw File_error(file, line.number, "part " + std::to_string(child) + " already has a parent (line " +
                                              std::to_string(it->second) + ")");
    tree.emplace_back(child, parent);
  }
  if (tree.empty()) throw File_error(file, "holds no 'child parent' line");
  return tree;
}

inline Part_tree read_part_tree(const std::string& path) { return parse_part_tree(read_text_file(path), path); }

/// Curves, one a line: vertex indices of a mesh with `vertices` vertices (0: not checked), or,
/// when `allow_points`, "xyz x1 y1 z1 x2 y2 z2 ..." (points, finite, a positive multiple of 3
/// numbers). Throws `File_error` naming the line.
inline std::vector<Curve_line> parse_curves(const std::string& bytes, const std::string& file,
                                            std::size_t vertices = 0, bool allow_points = false) {
  std::vector<Curve_line> curves;
  for (const Text_line& line : internal::text_lines(bytes)) {
    Curve_line curve;
    if (line.words[0] == "xyz") {
      if (!allow_points) throw File_error(file, line.number, "'xyz' points are not allowed here: give vertex indices");
      const std::size_t n = line.words.size() - 1;
      if (n == 0 || n % 3 != 0)
        throw File_error(file, line.number, "'xyz' needs a positive multiple of 3 numbers, got " + std::to_string(n));
      curve.points.resize(Eigen::Index(n / 3), 3);
      for (std::size_t i = 0; i < n; ++i)
        curve.points(Eigen::Index(i / 3), Eigen::Index(i % 3)) = internal::number(line.words[i + 1], file, line.number);
    } else {
      for (const std::string& word : line.words) {
        const int v = internal::integer(word, file, line.number);
        internal::check_vertex(v, vertices, "surface", file, line.number);
        curve.vertices.push_back(v);
      }
    }
    curves.push_back(std::move(curve));
  }
  if (curves.empty()) throw File_error(file, "holds no curve");
  return curves;
}

inline std::vector<Curve_line> read_curves(const std::string& path, std::size_t vertices = 0,
                                           bool allow_points = false) {
  return parse_curves(read_text_file(path), path, vertices, allow_points);
}

}  // namespace IO
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
