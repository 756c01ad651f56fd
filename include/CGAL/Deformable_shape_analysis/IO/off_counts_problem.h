// SPDX-License-Identifier: LGPL-3.0-or-later
// A guard in front of CGAL's OFF reader, used by the tools' mesh reading and the cortical
// surface readers: written by hand because CGAL's reader trusts the header's counts.
#ifndef CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_OFF_COUNTS_PROBLEM_H
#define CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_OFF_COUNTS_PROBLEM_H

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Deformable_shape_analysis {
namespace IO {

/// What is wrong with the counts of the text OFF file on `in` (of `file_size` bytes; the stream
/// is read, not rewound), or "" when nothing is: checked before CGAL's reader allocates for them: CGAL resizes
/// its arrays to the header's vertex and face counts and each face to its declared degree, so
/// a few bytes claiming 2e9 of either take minutes and gigabytes. Each vertex takes at least
/// 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n"); a face line declaring more vertices than the
/// mesh has and than it lists cannot be read. Other formats and binary OFF pass unchecked.
inline std::string off_counts_problem(std::istream& in, std::uintmax_t file_size) {
  std::string line;
  std::size_t number = 0;
  // The next line with content (comments cut); false at the end. Vertex lines are only skipped.
  auto next_line = [&] {
    while (std::getline(in, line)) {
      ++number;
      line.erase(std::min(line.find('#'), line.size()));
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  auto words = [&] {
    std::istringstream is(line);
    std::vector<std::string> w;
    for (std::string word; is >> word;) w.push_back(word);
    return w;
  };
  auto count = [](const std::string& w, unsigned long long& v) {
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    return ec == std::errc() && end == w.data() + w.size();
  };
  if (!next_line()) return {};
  std::vector<std::string> header = words();
  if (header[0].size() < 3 || header[0].compare(header[0].size() - 3, 3, "OFF") != 0 ||
      line.find("BINARY") != std::string::npos)
    return {};
  header.erase(header.begin());
  if (header.empty()) {
    if (!next_line()) return {};
    header = words();
  }
  unsigned long long vertices = 0, faces = 0;
  if (header.size() < 2 || !count(header[0], vertices) || !count(header[1], faces)) return {};  // CGAL refuses it
  if (vertices > file_size / 6 || faces > file_size / 8)
    return "the OFF header declares " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
           " faces, more than its " + std::to_string(file_size) + " bytes can hold (truncated, or a wrong header)";
  for (unsigned long long v = 0; v < vertices; ++v)
    if (!next_line()) return {};
  for (unsigned long long f = 0; f < faces && next_line(); ++f) {
    const std::size_t begin = line.find_first_not_of(" \t\r");
    const std::string first = line.substr(begin, line.find_first_of(" \t\r", begin) - begin);
    unsigned long long degree = 0;
    if (!count(first, degree)) return {};
    if (degree > vertices && degree + 1 > words().size())
      return "line " + std::to_string(number) + ": face " + std::to_string(f) + " declares " +
             std::to_string(degree) + " vertices (the mesh has " + std::to_string(vertices) + ") and lists " +
             std::to_string(words().size() - 1);
  }
  return {};
}

}  // namespace IO
}  // namespace Deformable_shape_analysis
}  // namespace CGAL

#endif
