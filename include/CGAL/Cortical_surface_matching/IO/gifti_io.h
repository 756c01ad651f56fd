// SPDX-License-Identifier: LGPL-3.0-or-later
// GIfTI surfaces (.surf.gii), per-vertex scalars (.shape.gii, .func.gii) and labels
// (.label.gii) through libgiftiio (Debian libgiftiio-dev; link -lgiftiio, which needs expat,
// niftiio and zlib: the CMake target `cortical_surface_io` carries them).
// Thread safety: libgiftiio keeps global state (its verbosity, which these functions set to 0
// during a call so that it prints nothing), so calls must not run concurrently.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_GIFTI_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_GIFTI_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>
#include <CGAL/Cortical_surface_matching/IO/internal/Gifti_support.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {


/// Options of the GIfTI writers.
struct Gifti_write_options {
  /// Stored as "AnatomicalStructurePrimary" metadata when non-empty (Workbench uses
  /// "CortexLeft" / "CortexRight").
  std::string anatomical_structure;
};

/// Reads a GIfTI surface: the first POINTSET array (n x 3, any numeric type) and the first
/// TRIANGLE array (m x 3). Gzip-compressed files (.gii.gz) are accepted. Throws `Io_error`
/// when either array is missing, malformed, or indexes out of range, or a coordinate is NaN.
inline Surface read_gifti_surface(const std::string& path) {
  internal::Gifti_image g;
  internal::read_gifti(path, g);
  const giiDataArray* points = internal::find_array(g.image, NIFTI_INTENT_POINTSET);
  const giiDataArray* triangles = internal::find_array(g.image, NIFTI_INTENT_TRIANGLE);
  if (!points) throw Io_error(path, "the GIfTI file has no POINTSET array (not a surface)");
  if (!triangles) throw Io_error(path, "the GIfTI file has no TRIANGLE array (not a surface)");
  long long nv = 0, nf = 0;
  const std::vector<double> p = internal::gifti_matrix(points, path, 3, nv);
  const std::vector<double> t = internal::gifti_matrix(triangles, path, 3, nf);
  Surface s;
  s.vertices.resize(nv, 3);
  for (long long i = 0; i < nv * 3; ++i) s.vertices.data()[i] = p[static_cast<std::size_t>(i)];
  s.faces.resize(nf, 3);
  for (long long i = 0; i < nf * 3; ++i) {
    const double v = t[static_cast<std::size_t>(i)];
    if (!(v >= 0 && v < static_cast<double>(nv)) || v != std::floor(v))
      throw Io_error(path, "triangle " + std::to_string(i / 3) + " refers to vertex " +
                               std::to_string(v) + " but the surface has " + std::to_string(nv) + " vertices");
    s.faces.data()[i] = static_cast<int>(v);
  }
  internal::check_surface(s, path);
  return s;
}

/// Writes a GIfTI surface: POINTSET float32 n x 3 and TRIANGLE int32 m x 3, base64 gzip
/// encoded, with an identity NIFTI_XFORM_UNKNOWN coordinate system. Coordinates round to float.
inline void write_gifti_surface(const std::string& path, const Surface& s,
                                const Gifti_write_options& options = {}) {
  internal::check_surface(s, path);
  internal::Gifti_image g;
  g.image = gifti_create_image(0, 0, 0, 0, nullptr, 0);
  if (!g.image) throw Io_error(path, "libgiftiio cannot create an image");
  giiDataArray* p = internal::add_array(g.image, NIFTI_INTENT_POINTSET, NIFTI_TYPE_FLOAT32,
                                        s.vertices.rows(), 3, path);
  float* pd = static_cast<float*>(p->data);
  for (Eigen::Index i = 0; i < s.vertices.size(); ++i) pd[i] = static_cast<float>(s.vertices.data()[i]);
  if (gifti_add_empty_CS(p) == 0 && p->numCS > 0) {
    giiCoordSystem* cs = p->coordsys[p->numCS - 1];
    cs->dataspace = gifti_strdup("NIFTI_XFORM_UNKNOWN");
    cs->xformspace = gifti_strdup("NIFTI_XFORM_UNKNOWN");
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) cs->xform[r][c] = r == c ? 1.0 : 0.0;
  }
  internal::add_structure(g.image, p, options.anatomical_structure);
  giiDataArray* t = internal::add_array(g.image, NIFTI_INTENT_TRIANGLE, NIFTI_TYPE_INT32,
                                        s.faces.rows(), 3, path);
  std::memcpy(t->data, s.faces.data(), sizeof(int) * static_cast<std::size_t>(s.faces.size()));
  internal::write_gifti(path, g.image);
}

/// Options of the GIfTI per-vertex readers.
struct Gifti_read_options : Per_vertex_options {
  /// Which data array (0-based, among the arrays that are neither POINTSET nor TRIANGLE) to
  /// read: a .func.gii time series has one per time point.
  int array = 0;
};


/// Reads one per-vertex array of a GIfTI shape/func file (any intent but POINTSET/TRIANGLE,
/// one value per vertex). `options.expected_vertices` checks the count.
inline std::vector<double> read_gifti_scalars(const std::string& path,
                                              const Gifti_read_options& options = {}) {
  internal::Gifti_image g;
  internal::read_gifti(path, g);
  const giiDataArray* da = internal::per_vertex_array(g.image, options.array, path);
  long long n = 0;
  std::vector<double> values = internal::gifti_matrix(da, path, 1, n);
  internal::apply_per_vertex_options(values, options, path, "values");
  return values;
}

/// Writes per-vertex scalars as a GIfTI shape file (intent SHAPE, float32).
inline void write_gifti_scalars(const std::string& path, const std::vector<double>& values,
                                const Gifti_write_options& options = {}) {
  if (values.empty()) throw Io_error(path, "no values to write");
  internal::Gifti_image g;
  g.image = gifti_create_image(0, 0, 0, 0, nullptr, 0);
  if (!g.image) throw Io_error(path, "libgiftiio cannot create an image");
  giiDataArray* da = internal::add_array(g.image, NIFTI_INTENT_SHAPE, NIFTI_TYPE_FLOAT32,
                                         static_cast<long long>(values.size()), 1, path);
  float* d = static_cast<float*>(da->data);
  for (std::size_t i = 0; i < values.size(); ++i) d[i] = static_cast<float>(values[i]);
  internal::add_structure(g.image, da, options.anatomical_structure);
  internal::write_gifti(path, g.image);
}

/// Reads a GIfTI label file: the first LABEL array (else the first per-vertex array, which must
/// hold integers) and the file's label table (key -> name, RGBA rounded to 0-255).
inline Labels read_gifti_labels(const std::string& path, const Gifti_read_options& options = {}) {
  internal::Gifti_image g;
  internal::read_gifti(path, g);
  const giiDataArray* da = internal::find_array(g.image, NIFTI_INTENT_LABEL);
  if (!da || options.array != 0) da = internal::per_vertex_array(g.image, options.array, path);
  long long n = 0;
  const std::vector<double> v = internal::gifti_matrix(da, path, 1, n);
  Labels labels;
  labels.values.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != std::floor(v[i]) || std::abs(v[i]) > 2147483647.0)
      throw Io_error(path, "value " + std::to_string(i) + " (" + std::to_string(v[i]) + ") is not an integer label");
    labels.values[i] = static_cast<int>(v[i]);
  }
  const giiLabelTable& t = g.image->labeltable;
  for (int k = 0; k < t.length; ++k) {
    Label_entry e;
    e.index = t.key ? t.key[k] : k;
    e.name = t.label && t.label[k] ? t.label[k] : "";
    for (int c = 0; c < 4; ++c) {
      const double x = t.rgba ? t.rgba[4 * k + c] : (c == 3 ? 1.0 : 0.0);
      e.rgba[c] = static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0));
    }
    labels.table.entries.push_back(e);
  }
  internal::apply_per_vertex_options(labels.values, options, path, "labels");
  return labels;
}

/// Writes a GIfTI label file: intent LABEL, int32, and `labels.table` as given (key = index,
/// colours stored as RGBA / 255, which `read_gifti_labels` rounds back exactly). For labels
/// without a table, `make_label_table()` makes one.
inline void write_gifti_labels(const std::string& path, const Labels& labels,
                               const Gifti_write_options& options = {}) {
  if (labels.values.empty()) throw Io_error(path, "no labels to write");
  internal::Gifti_image g;
  g.image = gifti_create_image(0, 0, 0, 0, nullptr, 0);
  if (!g.image) throw Io_error(path, "libgiftiio cannot create an image");
  giiDataArray* da = internal::add_array(g.image, NIFTI_INTENT_LABEL, NIFTI_TYPE_INT32,
                                         static_cast<long long>(labels.values.size()), 1, path);
  std::memcpy(da->data, labels.values.data(), sizeof(int) * labels.values.size());
  internal::add_structure(g.image, da, options.anatomical_structure);
  const int k = static_cast<int>(labels.table.entries.size());
  if (k > 0) {
    giiLabelTable& t = g.image->labeltable;
    t.length = k;
    t.key = static_cast<int*>(std::calloc(static_cast<std::size_t>(k), sizeof(int)));
    t.label = static_cast<char**>(std::calloc(static_cast<std::size_t>(k), sizeof(char*)));
    t.rgba = static_cast<float*>(std::calloc(static_cast<std::size_t>(4 * k), sizeof(float)));
    if (!t.key || !t.label || !t.rgba) throw Io_error(path, "out of memory for the label table");
    for (int i = 0; i < k; ++i) {
      const Label_entry& e = labels.table.entries[static_cast<std::size_t>(i)];
      t.key[i] = e.index;
      t.label[i] = gifti_strdup(e.name.c_str());
      for (int c = 0; c < 4; ++c) t.rgba[4 * i + c] = static_cast<float>(e.rgba[c] / 255.0);
    }
  }
  internal::write_gifti(path, g.image);
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
