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

#include <expat.h>
#include <nifti1_io.h>
#include <zlib.h>
extern "C" {  // libgiftiio's header has no C++ linkage guard
#include <gifti_io.h>
}

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

namespace internal {

/// A temporary file removed when this object dies (libgiftiio reads and writes named files
/// only, so gzip-compressed GIfTI goes through one).
class Temporary_file {
public:
  explicit Temporary_file(const std::string& suffix) {
    static std::atomic<unsigned> counter{0};
    const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = (std::filesystem::temp_directory_path() /
             ("cortical_io_" + std::to_string(tick) + "_" + std::to_string(counter++) + suffix))
                .string();
  }
  ~Temporary_file() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  Temporary_file(const Temporary_file&) = delete;
  Temporary_file& operator=(const Temporary_file&) = delete;
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

/// Sets libgiftiio's verbosity to 0 for the lifetime of this object.
class Quiet_gifti {
public:
  Quiet_gifti() : old_(gifti_get_verb()) { gifti_set_verb(0); }
  ~Quiet_gifti() { gifti_set_verb(old_); }

private:
  int old_;
};

struct Gifti_image {
  gifti_image* image = nullptr;
  ~Gifti_image() {
    if (image) gifti_free_image(image);
  }
};

inline bool is_gifti(const std::string& bytes) {
  std::size_t p = 0;
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF) p = 3;  // UTF-8 BOM
  while (p < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[p]))) ++p;
  return bytes.compare(p, 5, "<?xml") == 0 || bytes.compare(p, 6, "<GIFTI") == 0;
}

/// Reads the GIfTI file `path` (gzip-compressed or not) into `holder`.
inline void read_gifti(const std::string& path, Gifti_image& holder) {
  const std::string bytes = read_file_bytes(path);
  if (!is_gifti(bytes)) throw Io_error(path, "not a GIfTI file (no XML header)");
  // Well-formedness first, with expat (which libgiftiio uses too): a precise message, and
  // libgiftiio, which prints parse errors to stderr whatever its verbosity, never sees bad XML.
  {
    XML_Parser parser = XML_ParserCreate(nullptr);
    if (!parser) throw Io_error(path, "cannot create an XML parser");
    const bool ok = XML_Parse(parser, bytes.data(), static_cast<int>(bytes.size()), 1) == XML_STATUS_OK;
    const std::string message = ok ? "" : XML_ErrorString(XML_GetErrorCode(parser));
    const unsigned long line = ok ? 0 : static_cast<unsigned long>(XML_GetCurrentLineNumber(parser));
    XML_ParserFree(parser);
    if (!ok)
      throw Io_error(path, "cannot be read as GIfTI: malformed XML (" + message + " at line " +
                               std::to_string(line) + ")");
  }
  Quiet_gifti quiet;
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  unsigned char head[2] = {0, 0};
  const bool compressed =
      probe && std::fread(head, 1, 2, probe) == 2 && head[0] == 0x1f && head[1] == 0x8b;
  if (probe) std::fclose(probe);
  if (compressed) {
    Temporary_file plain(".gii");
    write_file_bytes(plain.path(), bytes);
    holder.image = gifti_read_image(plain.path().c_str(), 1);
  } else {
    holder.image = gifti_read_image(path.c_str(), 1);
  }
  if (!holder.image)
    throw Io_error(path, "cannot be read as GIfTI (malformed XML, unsupported encoding or corrupt data)");
  if (holder.image->numDA <= 0 || !holder.image->darray)
    throw Io_error(path, "the GIfTI file has no data arrays");
}

/// Value k of a data array as a double, for every GIfTI data type.
inline double gifti_value(const giiDataArray* da, long long k) {
  const void* d = da->data;
  switch (da->datatype) {
    case NIFTI_TYPE_FLOAT32: return static_cast<const float*>(d)[k];
    case NIFTI_TYPE_FLOAT64: return static_cast<const double*>(d)[k];
    case NIFTI_TYPE_INT32: return static_cast<const std::int32_t*>(d)[k];
    case NIFTI_TYPE_UINT32: return static_cast<const std::uint32_t*>(d)[k];
    case NIFTI_TYPE_INT16: return static_cast<const std::int16_t*>(d)[k];
    case NIFTI_TYPE_UINT16: return static_cast<const std::uint16_t*>(d)[k];
    case NIFTI_TYPE_INT8: return static_cast<const std::int8_t*>(d)[k];
    case NIFTI_TYPE_UINT8: return static_cast<const std::uint8_t*>(d)[k];
    case NIFTI_TYPE_INT64: return static_cast<double>(static_cast<const std::int64_t*>(d)[k]);
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/// The rows x cols values of a data array (row-major), whatever its index order.
inline std::vector<double> gifti_matrix(const giiDataArray* da, const std::string& path,
                                        long long cols_expected, long long& rows) {
  long long r = 0, c = 0;
  if (!da->data || gifti_DA_rows_cols(const_cast<giiDataArray*>(da), &r, &c) != 0)
    throw Io_error(path, "a GIfTI data array has no data or invalid dimensions");
  if (da->num_dim == 1) c = 1;
  if (cols_expected > 0 && c != cols_expected)
    throw Io_error(path, "a GIfTI " + std::string(gifti_intent_to_string(da->intent)) + " array has " +
                             std::to_string(c) + " columns, " + std::to_string(cols_expected) + " expected");
  std::vector<double> out(static_cast<std::size_t>(r * c));
  const bool column_major = da->ind_ord == GIFTI_IND_ORD_COL_MAJOR && c > 1;
  for (long long i = 0; i < r; ++i)
    for (long long j = 0; j < c; ++j) {
      const double v = gifti_value(da, column_major ? j * r + i : i * c + j);
      if (std::isnan(v) && da->datatype != NIFTI_TYPE_FLOAT32 && da->datatype != NIFTI_TYPE_FLOAT64)
        throw Io_error(path, "unsupported GIfTI data type " + std::string(gifti_datatype2str(da->datatype)));
      out[static_cast<std::size_t>(i * c + j)] = v;
    }
  rows = r;
  return out;
}

inline giiDataArray* find_array(gifti_image* g, int intent) {
  for (int i = 0; i < g->numDA; ++i)
    if (g->darray[i] && g->darray[i]->intent == intent) return g->darray[i];
  return nullptr;
}

/// Appends a row-major data array of `rows` x `cols` values of `datatype`; returns it.
inline giiDataArray* add_array(gifti_image* g, int intent, int datatype, long long rows, int cols,
                               const std::string& path) {
  if (gifti_add_empty_darray(g, 1) != 0) throw Io_error(path, "libgiftiio cannot add a data array");
  giiDataArray* da = g->darray[g->numDA - 1];
  da->intent = intent;
  da->datatype = datatype;
  da->ind_ord = GIFTI_IND_ORD_ROW_MAJOR;
  da->num_dim = cols > 1 ? 2 : 1;
  da->dims[0] = static_cast<int>(rows);
  da->dims[1] = cols > 1 ? cols : 0;
  da->encoding = GIFTI_ENCODING_B64GZ;
  da->endian = gifti_get_this_endian();
  int nbyper = 0, swapsize = 0;
  gifti_datatype_sizes(datatype, &nbyper, &swapsize);
  da->nbyper = nbyper;
  da->nvals = gifti_darray_nvals(da);
  const int index = g->numDA - 1;
  if (gifti_alloc_DA_data(g, &index, 1) != 0 || !da->data)
    throw Io_error(path, "libgiftiio cannot allocate a data array");
  return da;
}

inline void write_gifti(const std::string& path, gifti_image* g) {
  Quiet_gifti quiet;
  if (ends_with(path, ".gz")) {
    Temporary_file plain(".gii");
    if (gifti_write_image(g, plain.path().c_str(), 1) != 0)
      throw Io_error(path, "libgiftiio cannot write the file");
    write_file_bytes(path, read_file_bytes(plain.path()));
  } else if (gifti_write_image(g, path.c_str(), 1) != 0) {
    throw Io_error(path, "libgiftiio cannot write the file (directory missing or unwritable?)");
  }
}

inline void add_structure(gifti_image* g, giiDataArray* da, const std::string& structure) {
  if (structure.empty()) return;
  gifti_add_to_meta(&da->meta, "AnatomicalStructurePrimary", structure.c_str(), 1);
  gifti_add_to_meta(&g->meta, "AnatomicalStructurePrimary", structure.c_str(), 1);
}

}  // namespace internal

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

namespace internal {
inline const giiDataArray* per_vertex_array(gifti_image* g, int which, const std::string& path) {
  int k = 0;
  for (int i = 0; i < g->numDA; ++i) {
    const giiDataArray* da = g->darray[i];
    if (!da || da->intent == NIFTI_INTENT_POINTSET || da->intent == NIFTI_INTENT_TRIANGLE) continue;
    if (k++ == which) return da;
  }
  throw Io_error(path, "the GIfTI file has no per-vertex data array number " + std::to_string(which) +
                           " (it holds " + std::to_string(k) + ")");
}
}  // namespace internal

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
