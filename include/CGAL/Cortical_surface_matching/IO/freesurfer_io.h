// SPDX-License-Identifier: LGPL-3.0-or-later
// FreeSurfer's binary files: triangle surfaces (lh.white, lh.pial, lh.sphere, ...), "curv"
// per-vertex scalars (curv, sulc, thickness), .annot parcellations and ASCII .label subsets.
// Every reader also accepts the gzip-compressed file (detected by its magic bytes).
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_FREESURFER_IO_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_FREESURFER_IO_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

namespace internal {
constexpr std::uint32_t freesurfer_triangle_magic = 0xFFFFFE;
constexpr std::uint32_t freesurfer_curv_magic = 0xFFFFFF;  // also the (unsupported) quad magic
constexpr std::uint32_t freesurfer_new_quad_magic = 0xFFFFFD;

inline std::uint32_t magic24(const std::string& b) {
  if (b.size() < 3) return 0;
  const auto* p = reinterpret_cast<const unsigned char*>(b.data());
  return (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
}
inline int annotation_value(const Label_entry& e) {
  return e.rgba[0] + e.rgba[1] * 256 + e.rgba[2] * 65536;
}
}  // namespace internal

/// Whether `bytes` (decompressed) start with the FreeSurfer triangle-surface magic 0xFFFFFE.
inline bool is_freesurfer_surface(const std::string& bytes) {
  return internal::magic24(bytes) == internal::freesurfer_triangle_magic;
}
/// Whether `bytes` start with the "new" curv magic 0xFFFFFF.
inline bool is_freesurfer_curv(const std::string& bytes) {
  return internal::magic24(bytes) == internal::freesurfer_curv_magic;
}

/// Parses a FreeSurfer triangle surface held in `bytes` (see `read_freesurfer_surface`).
inline Surface parse_freesurfer_surface(const std::string& bytes, const std::string& path) {
  internal::Byte_reader in(bytes, path, true);
  const std::uint32_t magic = internal::magic24(bytes);
  if (magic == internal::freesurfer_curv_magic || magic == internal::freesurfer_new_quad_magic)
    in.fail("a FreeSurfer quadrilateral surface or a curv file, not a triangle surface (magic 0xFFFFFE expected)");
  if (magic != internal::freesurfer_triangle_magic)
    in.fail("not a FreeSurfer triangle surface (magic 0xFFFFFE expected)");
  // The creation line ends at the first '\n'; FreeSurfer writes a second, empty line.
  const std::size_t eol = bytes.find('\n', 3);
  if (eol == std::string::npos) in.fail("truncated file: the header line has no end");
  std::size_t p = eol + 1;
  if (p < bytes.size() && bytes[p] == '\n') ++p;
  in.seek(p);
  const std::int32_t nv = in.i32("vertex count"), nf = in.i32("face count");
  if (nv <= 0 || nf <= 0)
    in.fail("invalid header: " + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces");
  in.require(std::uint64_t(nv), 12, "vertex coordinates");
  Surface s;
  s.vertices.resize(nv, 3);
  for (std::int32_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) s.vertices(i, c) = static_cast<double>(in.f32());
  in.require(std::uint64_t(nf), 12, "face indices");
  s.faces.resize(nf, 3);
  for (std::int32_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) s.faces(f, c) = in.i32();
  internal::check_surface(s, path);
  return s;
}

/// Reads a FreeSurfer binary triangle surface (lh.white, lh.pial, lh.sphere, lh.inflated, ...):
/// big-endian; magic 0xFFFFFE (3 bytes), a creation line ended by "\n\n", int32 vertex count
/// n, int32 face count m, n x 3 float32 coordinates, m x 3 int32 indices; trailing tags (volume
/// geometry) are ignored. Gzip-compressed files are accepted. Throws `Io_error` on a wrong
/// magic, a truncated file, an index out of range or a non-finite coordinate. Cost O(n + m).
inline Surface read_freesurfer_surface(const std::string& path) {
  return parse_freesurfer_surface(internal::read_file_bytes(path), path);
}

/// Options of `write_freesurfer_surface()`.
struct Freesurfer_surface_write_options {
  /// The first header line (FreeSurfer writes "created by USER on DATE").
  std::string comment = "created by CGAL Cortical_surface_matching";
};

/// Writes a FreeSurfer binary triangle surface (float32 coordinates, so coordinates round to
/// float precision). Gzip-compressed when `path` ends in ".gz". Throws `Io_error`.
inline void write_freesurfer_surface(const std::string& path, const Surface& s,
                                     const Freesurfer_surface_write_options& options = {}) {
  internal::check_surface(s, path);
  if (options.comment.find('\n') != std::string::npos)
    throw Io_error(path, "the header comment must be a single line");
  internal::Byte_writer out;
  out.u8(0xFF); out.u8(0xFF); out.u8(0xFE);
  out.str(options.comment + "\n\n");
  out.i32(static_cast<std::int32_t>(s.vertices.rows()));
  out.i32(static_cast<std::int32_t>(s.faces.rows()));
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    for (int c = 0; c < 3; ++c) out.f32(static_cast<float>(s.vertices(i, c)));
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.i32(s.faces(f, c));
  internal::write_file_bytes(path, out.bytes);
}

/// Parses a curv file held in `bytes` (see `read_freesurfer_curv`).
inline std::vector<double> parse_freesurfer_curv(const std::string& bytes, const std::string& path,
                                                 const Per_vertex_options& options = {}) {
  internal::Byte_reader in(bytes, path, true);
  if (!is_freesurfer_curv(bytes))
    in.fail("not a FreeSurfer curv file in the new format (magic 0xFFFFFF expected; the "
            "pre-2000 format is not supported)");
  in.seek(3);
  const std::int32_t nv = in.i32("vertex count");
  in.i32("face count");
  const std::int32_t per_vertex = in.i32("values per vertex");
  if (nv <= 0) in.fail("invalid vertex count " + std::to_string(nv));
  if (per_vertex != 1)
    in.fail("holds " + std::to_string(per_vertex) + " values per vertex; only 1 is supported");
  in.require(std::uint64_t(nv), 4, "values");
  std::vector<double> values(static_cast<std::size_t>(nv));
  for (double& v : values) {
    v = static_cast<double>(in.f32());
    if (!std::isfinite(v)) in.fail("holds a non-finite value");
  }
  internal::apply_per_vertex_options(values, options, path, "values");
  return values;
}

/// Reads a FreeSurfer "curv" file in the new format (curv, sulc, thickness, area, ...):
/// big-endian; magic 0xFFFFFF, int32 vertex count n, int32 face count, int32 values per vertex
/// (must be 1), n float32. `options.expected_vertices` checks n against the surface.
inline std::vector<double> read_freesurfer_curv(const std::string& path,
                                                const Per_vertex_options& options = {}) {
  return parse_freesurfer_curv(internal::read_file_bytes(path), path, options);
}

/// Writes a curv file in the new format (float32 values). `number_of_faces` is stored in the
/// header only (FreeSurfer tools ignore it). Gzip-compressed when `path` ends in ".gz".
inline void write_freesurfer_curv(const std::string& path, const std::vector<double>& values,
                                  std::size_t number_of_faces = 0) {
  if (values.empty()) throw Io_error(path, "no values to write");
  internal::Byte_writer out;
  out.u8(0xFF); out.u8(0xFF); out.u8(0xFF);
  out.i32(static_cast<std::int32_t>(values.size()));
  out.i32(static_cast<std::int32_t>(number_of_faces));
  out.i32(1);
  for (double v : values) out.f32(static_cast<float>(v));
  internal::write_file_bytes(path, out.bytes);
}

/// Parses an .annot file held in `bytes` (see `read_freesurfer_annot`).
inline Labels parse_freesurfer_annot(const std::string& bytes, const std::string& path,
                                     const Per_vertex_options& options = {}) {
  internal::Byte_reader in(bytes, path, true);
  const std::int32_t nv = in.i32("vertex count");
  if (nv <= 0) in.fail("not a FreeSurfer annotation (invalid vertex count " + std::to_string(nv) + ")");
  in.require(std::uint64_t(nv), 8, "vertex/annotation pairs");
  std::vector<std::int32_t> annotation(static_cast<std::size_t>(nv), 0);
  std::vector<char> seen(static_cast<std::size_t>(nv), 0);
  for (std::int32_t k = 0; k < nv; ++k) {
    const std::int32_t v = in.i32(), a = in.i32();
    if (v < 0 || v >= nv)
      in.fail("annotation pair " + std::to_string(k) + " names vertex " + std::to_string(v) +
              " of " + std::to_string(nv));
    annotation[static_cast<std::size_t>(v)] = a;
    seen[static_cast<std::size_t>(v)] = 1;
  }
  Labels labels;
  auto read_name = [&]() {
    const std::int32_t len = in.i32("name length");
    if (len < 0 || len > (1 << 20)) in.fail("invalid name length " + std::to_string(len));
    std::string s = in.str(static_cast<std::size_t>(len), "name");
    const std::size_t nul = s.find('\0');
    if (nul != std::string::npos) s.resize(nul);
    return s;
  };
  auto read_colour = [&](Label_entry& e) {
    for (int c = 0; c < 4; ++c) {
      const std::int32_t x = in.i32("colour");
      if (x < 0 || x > 255) in.fail("colour component " + std::to_string(x) + " outside 0-255");
      e.rgba[c] = static_cast<std::uint8_t>(c == 3 ? 255 - x : x);
    }
  };
  if (!in.at_end()) {
    const std::int32_t tag = in.i32("colour table tag");
    if (tag != 1) in.fail("unknown tag " + std::to_string(tag) + " after the annotation values");
    const std::int32_t count_or_version = in.i32("colour table header");
    if (count_or_version > 0) {  // the original format: entries numbered 0, 1, ...
      if (count_or_version > (1 << 20)) in.fail("invalid colour table size");
      read_name();  // the colour table's file name
      for (std::int32_t i = 0; i < count_or_version; ++i) {
        Label_entry e;
        e.index = i;
        e.name = read_name();
        read_colour(e);
        labels.table.entries.push_back(e);
      }
    } else {
      if (count_or_version != -2)  // the version, negated (not negated here: -INT32_MIN overflows)
        in.fail("colour table version " + std::to_string(-std::int64_t(count_or_version)) + " (only 2 is supported)");
      const std::int32_t max_entries = in.i32("colour table size");
      read_name();
      const std::int32_t count = in.i32("colour table entry count");
      if (count < 0 || count > (1 << 20) || max_entries < 0) in.fail("invalid colour table size");
      for (std::int32_t i = 0; i < count; ++i) {
        Label_entry e;
        e.index = in.i32("structure index");
        e.name = read_name();
        read_colour(e);
        labels.table.entries.push_back(e);
      }
    }
  }
  // Annotation value = R + 256 G + 65536 B -> the entry's index; values not in the table -> -1.
  std::unordered_map<std::int32_t, int> index_of;
  for (const Label_entry& e : labels.table.entries)
    index_of.emplace(internal::annotation_value(e), e.index);
  labels.values.resize(static_cast<std::size_t>(nv));
  for (std::size_t i = 0; i < annotation.size(); ++i) {
    auto it = seen[i] ? index_of.find(annotation[i]) : index_of.end();
    labels.values[i] = it == index_of.end() ? -1 : it->second;
  }
  internal::apply_per_vertex_options(labels.values, options, path, "labels");
  return labels;
}

/// Reads a FreeSurfer .annot parcellation (lh.aparc.annot, lh.aparc.a2009s.annot, ...):
/// big-endian; int32 n, n pairs (vertex, annotation value), then tag 1 and a colour table in the
/// original or the version-2 format (index, name, R, G, B, T). A vertex's label is the index of
/// the entry whose value R + 256 G + 65536 B equals its annotation value (as nibabel does), or
/// -1 when no entry has it. Throws `Io_error` on truncation, a vertex index out of range or a
/// count different from `options.expected_vertices`.
inline Labels read_freesurfer_annot(const std::string& path, const Per_vertex_options& options = {}) {
  return parse_freesurfer_annot(internal::read_file_bytes(path), path, options);
}

/// Writes a FreeSurfer .annot with a version-2 colour table. Every label value other than -1
/// must have an entry in `labels.table`, and the entries' RGB colours must be distinct (the
/// annotation value is the colour). Vertices labelled -1 get annotation value 0, as FreeSurfer
/// writes unlabelled vertices; they read back as -1, or as the black (0, 0, 0) entry when the
/// table has one (FreeSurfer's "Unknown" in the a2009s tables). Throws `Io_error` otherwise.
/// See `make_label_table()`.
inline void write_freesurfer_annot(const std::string& path, const Labels& labels) {
  if (labels.values.empty()) throw Io_error(path, "no labels to write");
  std::map<int, int> value_of;
  std::map<int, int> owner_of_colour;
  for (const Label_entry& e : labels.table.entries) {
    const int v = internal::annotation_value(e);
    if (!owner_of_colour.emplace(v, e.index).second)
      throw Io_error(path, "label table entries " + std::to_string(owner_of_colour[v]) + " and " +
                               std::to_string(e.index) + " have the same colour; .annot identifies labels by colour");
    if (e.index < 0 || !value_of.emplace(e.index, v).second)
      throw Io_error(path, "label table index " + std::to_string(e.index) + " is negative or repeated");
  }
  internal::Byte_writer out;
  out.i32(static_cast<std::int32_t>(labels.values.size()));
  for (std::size_t i = 0; i < labels.values.size(); ++i) {
    const int l = labels.values[i];
    int value = 0;
    if (l != -1) {
      auto it = value_of.find(l);
      if (it == value_of.end())
        throw Io_error(path, "vertex " + std::to_string(i) + " has label " + std::to_string(l) +
                                 ", which the label table does not list");
      value = it->second;
    }
    out.i32(static_cast<std::int32_t>(i));
    out.i32(value);
  }
  out.i32(1);
  out.i32(-2);
  out.i32(labels.table.entries.empty() ? 0 : value_of.rbegin()->first + 1);
  const std::string table_name = std::string("CGAL Cortical_surface_matching") + '\0';
  out.i32(static_cast<std::int32_t>(table_name.size()));
  out.str(table_name);
  out.i32(static_cast<std::int32_t>(labels.table.entries.size()));
  for (const Label_entry& e : labels.table.entries) {
    out.i32(e.index);
    const std::string name = e.name + '\0';
    out.i32(static_cast<std::int32_t>(name.size()));
    out.str(name);
    for (int c = 0; c < 3; ++c) out.i32(e.rgba[c]);
    out.i32(255 - e.rgba[3]);
  }
  internal::write_file_bytes(path, out.bytes);
}

/// A label table for the distinct values >= 0 of `values`: names "label_<index>", distinct
/// non-black colours (a fixed hash of the index), opaque. For writers that need a table.
inline Label_table make_label_table(const std::vector<int>& values) {
  std::map<int, int> used;
  for (int v : values)
    if (v >= 0) used.emplace(v, 0);
  Label_table table;
  std::map<int, int> colours;
  for (const auto& [index, unused] : used) {
    (void)unused;
    std::uint32_t h = static_cast<std::uint32_t>(index) * 2654435761u + 12345u;
    for (;;) {
      h ^= h >> 13; h *= 0x5bd1e995u; h ^= h >> 15;
      const int value = static_cast<int>(h & 0xFFFFFF);
      if (value != 0 && colours.emplace(value, index).second) break;
    }
    Label_entry e;
    e.index = index;
    e.name = "label_" + std::to_string(index);
    e.rgba = {{std::uint8_t(h & 0xFF), std::uint8_t((h >> 8) & 0xFF), std::uint8_t((h >> 16) & 0xFF), 255}};
    table.entries.push_back(e);
  }
  return table;
}

/// Reads a FreeSurfer ASCII .label file: a "#" comment line, the count k, then k lines
/// "vertex x y z value". With `options.expected_vertices` non-zero every vertex index must be
/// below it. Throws `Io_error` on a malformed line, a wrong count or an index out of range.
inline Label_subset read_freesurfer_label(const std::string& path,
                                          const Per_vertex_options& options = {}) {
  const std::string bytes = internal::read_file_bytes(path);
  std::istringstream in(bytes);
  Label_subset label;
  std::string line;
  std::getline(in, line);
  if (line.empty() || line[0] != '#')
    throw Io_error(path, "not a FreeSurfer .label file (the first line must start with '#')");
  label.comment = line.substr(1);
  long long count = -1;
  if (!(in >> count) || count < 0)
    throw Io_error(path, "the second line must be the number of vertices");
  if (static_cast<unsigned long long>(count) > bytes.size())
    throw Io_error(path, "declares " + std::to_string(count) + " vertices, more than the file can hold");
  label.vertices.resize(static_cast<std::size_t>(count));
  label.positions.resize(count, 3);
  label.values.resize(static_cast<std::size_t>(count));
  for (long long k = 0; k < count; ++k) {
    long long v;
    double x, y, z, value;
    if (!(in >> v >> x >> y >> z >> value))
      throw Io_error(path, "line " + std::to_string(k + 3) + ": expected \"vertex x y z value\" (" +
                               std::to_string(count) + " lines declared)");
    if (v < 0 || v > std::numeric_limits<int>::max() ||
        (options.expected_vertices != 0 && static_cast<std::size_t>(v) >= options.expected_vertices))
      throw Io_error(path, "line " + std::to_string(k + 3) + ": vertex " + std::to_string(v) +
                               " out of range" +
                               (options.expected_vertices ? " for a surface of " + std::to_string(options.expected_vertices) + " vertices" : std::string()));
    label.vertices[static_cast<std::size_t>(k)] = static_cast<int>(v);
    label.positions.row(k) << x, y, z;
    label.values[static_cast<std::size_t>(k)] = value;
  }
  std::string rest;
  if (in >> rest) throw Io_error(path, "more lines than the declared " + std::to_string(count));
  return label;
}

/// Writes a FreeSurfer ASCII .label file (coordinates and values with 17 significant digits).
inline void write_freesurfer_label(const std::string& path, const Label_subset& label) {
  if (static_cast<std::size_t>(label.positions.rows()) != label.vertices.size() ||
      label.values.size() != label.vertices.size())
    throw Io_error(path, "the label's vertices, positions and values differ in number");
  std::ostringstream out;
  out << std::setprecision(17);
  out << '#' << (label.comment.empty() ? "!ascii label, from CGAL Cortical_surface_matching" : label.comment) << '\n';
  out << label.vertices.size() << '\n';
  for (std::size_t k = 0; k < label.vertices.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    out << label.vertices[k] << ' ' << label.positions(r, 0) << ' ' << label.positions(r, 1) << ' '
        << label.positions(r, 2) << ' ' << label.values[k] << '\n';
  }
  internal::write_file_bytes(path, out.str());
}

/// Per-vertex mask of a label subset: `inside` at its vertices, `outside` elsewhere (n values).
inline std::vector<int> label_subset_to_values(const Label_subset& label, std::size_t n,
                                               int inside = 1, int outside = 0) {
  std::vector<int> values(n, outside);
  for (int v : label.vertices) {
    if (v < 0 || static_cast<std::size_t>(v) >= n)
      throw Surface_mesh_flows::Invalid_input("label vertex " + std::to_string(v) +
                                              " out of range for a surface of " + std::to_string(n) + " vertices");
    values[static_cast<std::size_t>(v)] = inside;
  }
  return values;
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
