// SPDX-License-Identifier: LGPL-3.0-or-later
// libFuzzer target of the binary and text parsers of the cortical formats (FreeSurfer surface,
// curv and .annot, .mz3, MNI .obj, one-value-per-line text) and of the GIfTI check that runs
// before libgiftiio (XML well-formedness and the size of every data array). Every input is given to every
// parser. Each must either refuse it with `Io_error` (any other exception, a crash, a
// sanitizer report or a huge allocation is a failure) or return data satisfying the format's
// invariants, checked here with aborts (never compiled out):
// - a surface has finite coordinates and face indices in range;
// - per-vertex data has as many values as the header declares, labels are -1 or table indices.
#include <CGAL/Cortical_surface_matching/IO/freesurfer_io.h>
#include <CGAL/Cortical_surface_matching/IO/gifti_io.h>
#include <CGAL/Cortical_surface_matching/IO/mni_obj_io.h>
#include <CGAL/Cortical_surface_matching/IO/mz3_io.h>
#include <CGAL/Cortical_surface_matching/IO/text_io.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

namespace {

namespace cio = CGAL::Cortical_surface_matching::IO;

void assert_invariant(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "parser invariant violated: %s\n", what);
  std::abort();
}

void assert_valid_surface(const cio::Surface& s) {
  assert_invariant(s.vertices.rows() > 0 && s.faces.rows() > 0, "an empty surface was accepted");
  assert_invariant(s.vertices.allFinite(), "a non-finite coordinate was accepted");
  assert_invariant((s.faces.array() >= 0).all() && (s.faces.array() < s.vertices.rows()).all(),
                   "a face index out of range was accepted");
}

template <class F>
void run(F&& parse) {
  try {
    parse();
  } catch (const cio::Io_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  run([&] { assert_valid_surface(cio::parse_freesurfer_surface(bytes, "fuzz")); });
  run([&] {
    const std::vector<double> v = cio::parse_freesurfer_curv(bytes, "fuzz");
    assert_invariant(bytes.size() >= 15 + 4 * v.size(), "more curv values than bytes");
  });
  run([&] {
    const cio::Labels l = cio::parse_freesurfer_annot(bytes, "fuzz");
    std::set<int> indices;
    for (const auto& e : l.table.entries) indices.insert(e.index);
    for (int v : l.values) assert_invariant(v == -1 || indices.count(v), "a label outside the table");
    assert_invariant(bytes.size() >= 4 + 8 * l.values.size(), "more labels than bytes");
  });
  run([&] {
    const cio::Mz3_data d = cio::parse_mz3(bytes, "fuzz");
    if (d.surface.number_of_vertices()) assert_valid_surface(d.surface);
    for (const auto& layer : d.layers) assert_invariant(!layer.empty(), "an empty layer");
  });
  run([&] { assert_valid_surface(cio::parse_mni_obj(bytes, "fuzz")); });
  run([&] { cio::internal::validate_gifti_xml(bytes, "fuzz"); });
  run([&] {
    for (double v : cio::parse_text_scalars(bytes, "fuzz")) assert_invariant(std::isfinite(v), "a non-finite value");
  });
  return 0;
}
