// SPDX-License-Identifier: LGPL-3.0-or-later
// One entry point per kind of data that picks the format from the file's content (magic bytes,
// after transparent gzip decompression) and, where the content does not tell, its extension.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_READ_CORTICAL_DATA_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_READ_CORTICAL_DATA_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/freesurfer_io.h>
#include <CGAL/Cortical_surface_matching/IO/gifti_io.h>
#include <CGAL/Cortical_surface_matching/IO/mni_obj_io.h>
#include <CGAL/Cortical_surface_matching/IO/mz3_io.h>
#include <CGAL/Cortical_surface_matching/IO/polygon_soup_io.h>
#include <CGAL/Cortical_surface_matching/IO/text_io.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <string>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// The formats `read_surface` recognises.
enum class Surface_format { freesurfer, gifti, mz3, mni_obj, off, ply, obj };

/// Reads a triangle surface in any supported format, gzip-compressed or not. Detection, in
/// order: FreeSurfer magic 0xFFFFFE; "MZ" (mz3); an XML header (GIfTI); "P " (MNI .obj); else
/// the extension without ".gz": .off, .ply, .obj (CGAL). Vertex order is the file's.
/// Throws `Io_error` naming the file and the problem. `format`, if given, receives the format.
inline Surface read_surface(const std::string& path, Surface_format* format = nullptr) {
  const std::string bytes = internal::read_file_bytes(path);
  auto set = [&](Surface_format f) { if (format) *format = f; };
  if (is_freesurfer_surface(bytes)) { set(Surface_format::freesurfer); return parse_freesurfer_surface(bytes, path); }
  if (is_freesurfer_curv(bytes))
    throw Io_error(path, "a FreeSurfer curv file (or quadrilateral surface), not a triangle surface");
  if (is_mz3(bytes)) {
    set(Surface_format::mz3);
    Mz3_data d = parse_mz3(bytes, path);
    if (d.surface.number_of_vertices() == 0) throw Io_error(path, "the .mz3 file holds per-vertex data but no surface");
    return std::move(d.surface);
  }
  if (internal::is_gifti(bytes)) { set(Surface_format::gifti); return read_gifti_surface(path); }
  if (is_mni_obj(bytes)) { set(Surface_format::mni_obj); return parse_mni_obj(bytes, path); }
  const std::string e = internal::extension_without_gz(path);
  if (e == ".off" || e == ".ply" || e == ".obj") {
    set(e == ".off" ? Surface_format::off : e == ".ply" ? Surface_format::ply : Surface_format::obj);
    return parse_polygon_soup(bytes, e, path);
  }
  throw Io_error(path, "unknown surface format (not FreeSurfer, GIfTI, mz3, MNI obj, and the "
                       "extension \"" + e + "\" is not .off, .ply or .obj)");
}

/// Reads per-vertex scalars: FreeSurfer curv (magic 0xFFFFFF), GIfTI shape/func (first
/// per-vertex array), .mz3 (first scalar layer), else text with one value per line (.txt,
/// .csv). `options` selects the first n values and checks the count (see `Per_vertex_options`).
inline std::vector<double> read_scalars(const std::string& path, const Per_vertex_options& options = {}) {
  const std::string bytes = internal::read_file_bytes(path);
  if (is_freesurfer_curv(bytes)) return parse_freesurfer_curv(bytes, path, options);
  if (is_freesurfer_surface(bytes)) throw Io_error(path, "a FreeSurfer surface, not per-vertex scalars");
  if (internal::is_gifti(bytes)) {
    Gifti_read_options g;
    static_cast<Per_vertex_options&>(g) = options;
    return read_gifti_scalars(path, g);
  }
  if (is_mz3(bytes)) {
    Mz3_data d = parse_mz3(bytes, path);
    if (d.layers.empty()) throw Io_error(path, "the .mz3 file has no scalar layer");
    internal::apply_per_vertex_options(d.layers.front(), options, path, "values");
    return std::move(d.layers.front());
  }
  return parse_text_scalars(bytes, path, options);
}

/// Reads per-vertex labels: FreeSurfer .annot (by extension), GIfTI label files, FreeSurfer
/// .label subsets (by extension or their "#!ascii label" first line; vertices inside get 1,
/// others 0, which needs `options.expected_vertices`), .mz3 (first scalar layer), else text
/// with one integer per line (.txt, one-column .csv). Throws `Io_error`.
inline Labels read_labels(const std::string& path, const Per_vertex_options& options = {}) {
  const std::string e = internal::extension_without_gz(path);
  if (e == ".annot") return read_freesurfer_annot(path, options);
  const std::string bytes = internal::read_file_bytes(path);
  if (internal::is_gifti(bytes)) {
    Gifti_read_options g;
    static_cast<Per_vertex_options&>(g) = options;
    return read_gifti_labels(path, g);
  }
  if (e == ".label" || bytes.compare(0, 13, "#!ascii label") == 0) {
    if (options.expected_vertices == 0)
      throw Io_error(path, "a FreeSurfer .label subset: the surface's vertex count is needed "
                           "(Per_vertex_options::expected_vertices) to make per-vertex labels");
    Labels labels;
    labels.values = label_subset_to_values(read_freesurfer_label(path, options), options.expected_vertices);
    return labels;
  }
  if (is_mz3(bytes)) {
    Labels labels = mz3_layer_labels(parse_mz3(bytes, path), path);
    internal::apply_per_vertex_options(labels.values, options, path, "labels");
    return labels;
  }
  if (is_freesurfer_surface(bytes) || is_freesurfer_curv(bytes))
    throw Io_error(path, "a FreeSurfer surface or curv file, not labels");
  return read_text_labels(path, options);
}

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
