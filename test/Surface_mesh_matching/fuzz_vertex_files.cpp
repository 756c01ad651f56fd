// SPDX-License-Identifier: LGPL-3.0-or-later
// libFuzzer target of the text readers of Surface_mesh_matching/IO/vertex_files.h (part labels,
// landmarks, part trees, curves). Every input goes to every parser, once without the meshes'
// vertex counts and once with a count taken from the input's first byte. Each must either
// refuse it with `File_error` (any other exception, a crash, a sanitizer report or a huge
// allocation is a failure) or return what its documentation promises, checked here with
// aborts (never compiled out).
#include <CGAL/Surface_mesh_matching/IO/vertex_files.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace {

namespace io = CGAL::Surface_mesh_matching::IO;

void assert_invariant(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "parser invariant violated: %s\n", what);
  std::abort();
}

bool in_range(int v, std::size_t count) { return count == 0 || (v >= 0 && std::size_t(v) < count); }

template <class F>
void run(F&& parse) {
  try {
    parse();
  } catch (const io::File_error&) {
  }
}

void parse_all(const std::string& bytes, std::size_t count) {
  run([&] {
    const std::vector<int> labels = io::parse_vertex_labels(bytes, "fuzz", count);
    assert_invariant(!labels.empty() && (count == 0 || labels.size() == count), "wrong label count");
    assert_invariant(labels.size() <= bytes.size() / 2 + 1, "more labels than lines");
  });
  run([&] {
    std::set<int> seen;
    for (const auto& [a, b] : io::parse_vertex_pairs(bytes, "fuzz", count, count)) {
      assert_invariant(in_range(a, count) && in_range(b, count), "a landmark vertex out of range");
      assert_invariant(seen.insert(a).second, "a template vertex with two landmarks");
    }
  });
  run([&] {
    std::set<int> children;
    for (const auto& [child, parent] : io::parse_part_tree(bytes, "fuzz")) {
      assert_invariant(child != parent, "a part that is its own parent");
      assert_invariant(children.insert(child).second, "a part with two parents");
    }
  });
  run([&] {
    for (const io::Curve_line& c : io::parse_curves(bytes, "fuzz", count, true)) {
      assert_invariant(c.vertices.empty() != (c.points.rows() == 0), "a curve of both vertices and points");
      for (int v : c.vertices) assert_invariant(in_range(v, count), "a curve vertex out of range");
      assert_invariant(c.points.allFinite(), "a non-finite curve point");
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  parse_all(bytes, 0);
  if (size > 0) parse_all(bytes, std::size_t(data[0] % 16) + 1);
  return 0;
}
