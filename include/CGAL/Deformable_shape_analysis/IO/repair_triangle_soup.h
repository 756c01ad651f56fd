// SPDX-License-Identifier: LGPL-3.0-or-later
// Repairs the artefacts real meshes carry (faces oriented against their neighbours, zero-area
// faces from coincident vertices) while keeping the vertex indexing, and reports what was
// repaired or tolerated (open or non-manifold parts, self-intersections). Shared by the mesh
// reading of the tools and the cortical surface readers.
#ifndef CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_REPAIR_TRIANGLE_SOUP_H
#define CGAL_DEFORMABLE_SHAPE_ANALYSIS_IO_REPAIR_TRIANGLE_SOUP_H

#include <CGAL/Deformable_shape_analysis/Invalid_input.h>
#include <CGAL/Deformable_shape_analysis/IO/internal/Soup_topology.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Deformable_shape_analysis {
namespace IO {

/// The points of a triangle soup (`repair_triangle_soup()`).
using Soup_point = Exact_predicates_inexact_constructions_kernel::Point_3;
/// A triangle of a soup: three indices into its points.
using Soup_triangle = std::array<std::size_t, 3>;

/// What `repair_triangle_soup()` does. Defaults: orient (outward when closed), separate
/// coincident vertices, count self-intersections, accept open surfaces.
struct Repair_options {
  /// Make the face orientation consistent (CGAL `orient_polygon_soup`, which reverses the
  /// faces that disagree with their component's first face and duplicates a vertex only where
  /// the surface is pinched or an edge has more than two faces), then give each component the
  /// orientation most of its faces had (so one reversed face is the one reversed, whichever).
  bool orient = true;
  /// Then, with `orient`, reverse a closed surface whose enclosed volume is negative (inward),
  /// even one whose orientation was already consistent.
  bool orient_outward = true;
  /// Remove zero-area faces by moving one of their vertices a tiny distance instead of merging
  /// vertices (which would renumber them): a coincident vertex (the higher index of the pair)
  /// or the middle one of three collinear vertices moves towards the centroid of its other
  /// neighbours by `relative_displacement` times the mean length of its non-zero edges
  /// (doubled, up to 10 times, while a face stays degenerate). Exact predicates decide.
  bool separate_coincident_vertices = true;
  double relative_displacement = 1e-3;  ///< about 1 micrometre on a 1 mm cortical mesh
  /// Count intersecting face pairs (CGAL `self_intersections`, exact predicates; about 1 s for
  /// 330K faces). Tolerated and reported, never repaired.
  bool count_self_intersections = true;
  /// Throw `Invalid_input` unless the result is a closed manifold triangle mesh.
  bool require_closed = false;
};

/// What `repair_triangle_soup()` did and found. `messages` has one human-readable line per
/// repair or tolerated problem (empty for a clean surface), each starting with the surface's
/// name, for a tool to print as warnings: first the `repair_messages` lines saying what was
/// changed, then the problems found and tolerated.
struct Repair_report {
  std::size_t input_vertices = 0, input_faces = 0;
  std::vector<int> removed_faces;      ///< input faces with a repeated vertex index (removed)
  std::vector<int> reversed_faces;     ///< faces (after removal) reversed to agree with neighbours
  bool reversed_all = false;           ///< all faces reversed to make the closed surface outward
  /// Vertices appended by the orientation where the surface is pinched or an edge has more
  /// than two faces: (new index, original index). Empty means the vertex indexing is unchanged.
  std::vector<std::pair<int, int>> duplicated_vertices;
  std::vector<int> displaced_vertices;  ///< vertices moved to give zero-area faces an area
  double max_displacement = 0;          ///< largest such move (input units)
  std::size_t zero_area_faces = 0;       ///< found in the input
  std::size_t zero_area_faces_left = 0;  ///< after the repair (0 unless separation is off or failed)
  std::size_t boundary_edges = 0;        ///< edges with one face (of the result)
  /// Edges of the input with more than two faces (the orientation then duplicates vertices to
  /// separate them), and the first of them by its vertices ({-1, -1}: none).
  std::size_t non_manifold_edges = 0;
  std::pair<int, int> first_non_manifold_edge{-1, -1};
  std::size_t isolated_vertices = 0;     ///< vertices in no face (kept: indexing)
  std::size_t connected_components = 0;
  long euler_characteristic = 0;  ///< V - E + F of the result, over the vertices in faces (2 for a sphere)
  bool polygon_mesh = false;      ///< CGAL can build a manifold, oriented polygon mesh of it
  bool closed = false;            ///< polygon_mesh and no boundary edge
  bool self_intersections_counted = false;
  std::size_t self_intersecting_pairs = 0;
  std::vector<std::string> messages;
  std::size_t repair_messages = 0;  ///< the first this many of `messages` say what was changed

  bool vertex_indexing_kept() const { return duplicated_vertices.empty(); }
  /// Whether the surface's vertices or faces were changed.
  bool changed() const {
    return !removed_faces.empty() || !reversed_faces.empty() || reversed_all ||
           !duplicated_vertices.empty() || !displaced_vertices.empty();
  }
};

namespace internal {

/// Records what orient_polygon_soup changes into the report.
struct Orientation_recorder : Polygon_mesh_processing::Default_orientation_visitor {
  Repair_report* report = nullptr;
  void polygon_orientation_reversed(std::size_t f) { report->reversed_faces.push_back(static_cast<int>(f)); }
  void duplicated_vertex(std::size_t original, std::size_t added) {
    report->duplicated_vertices.emplace_back(static_cast<int>(added), static_cast<int>(original));
  }
};

}  // namespace internal

/// Repairs the triangle soup (`points`, `triangles`) in place and reports (see
/// `Repair_options` for each step):
/// 1. faces with a repeated vertex index are removed (face indices after them shift);
/// 2. orientation made consistent, each component keeping its majority orientation, then
///    (`orient_outward`) outward on a closed surface (signed volume > 0);
/// 3. zero-area faces given an area by moving single vertices (vertex count unchanged);
/// 4. topology checked: boundary and non-manifold edges, components, Euler characteristic,
///    whether CGAL can build a polygon mesh; self-intersections counted.
/// Points are never reordered or merged: point i stays point i (labels, landmarks and ground
/// truth given per vertex stay valid); only a pinched vertex or a non-manifold edge can make
/// step 2 append duplicates, reported in `duplicated_vertices`.
/// Throws `Invalid_input` (message starting with `name`) on no points or no triangles, a
/// non-finite coordinate, an index out of range, or, with `require_closed`, a surface that is
/// open or not a manifold polygon mesh.
/// Cost O(n log n) plus the self-intersection test (O(m log m) with an AABB tree).
inline Repair_report repair_triangle_soup(std::vector<Soup_point>& points, std::vector<Soup_triangle>& triangles,
                                          const Repair_options& options = {},
                                          const std::string& name = "surface") {
  using Kernel = Exact_predicates_inexact_constructions_kernel;
  using Mesh = Surface_mesh<Soup_point>;
  const auto n = [](std::size_t k) { return std::to_string(k); };
  if (points.empty() || triangles.empty()) throw Invalid_input(name + ": the surface has no vertices or no faces");
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(points[i][c])) throw Invalid_input(name + ": vertex " + n(i) + " has a non-finite coordinate");
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (std::size_t v : triangles[f])
      if (v >= points.size())  // printed signed: a negative index read into an unsigned one
        throw Invalid_input(name + ": face " + n(f) + " refers to vertex " + std::to_string(static_cast<long long>(v)) +
                            " but the surface has " + n(points.size()) + " vertices");
  Repair_report report;
  report.input_vertices = points.size();
  report.input_faces = triangles.size();

  // 1. Faces with a repeated index cannot be given an area by moving vertices.
  std::vector<Soup_triangle>& faces = triangles;
  {
    std::size_t kept = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Soup_triangle& t = faces[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) report.removed_faces.push_back(static_cast<int>(f));
      else faces[kept++] = t;
    }
    faces.resize(kept);
  }
  if (faces.empty()) throw Invalid_input(name + ": every face has a repeated vertex: no faces are left");

  // 2a. Consistent orientation; non-manifold edges are those of the input.
  internal::Edge_counts edges = internal::edge_counts(faces);
  report.non_manifold_edges = edges.non_manifold;
  report.first_non_manifold_edge = edges.first_non_manifold;
  const bool oriented_manifold = internal::is_oriented_manifold_soup(faces, points.size());
  const bool reorienting = options.orient && !oriented_manifold;
  if (reorienting) {
    internal::Orientation_recorder recorder;
    recorder.report = &report;
    Polygon_mesh_processing::orient_polygon_soup(points, faces, parameters::visitor(recorder));
    if (!report.duplicated_vertices.empty()) edges = internal::edge_counts(faces);
  }
  report.boundary_edges = edges.boundary;

  // 3. Zero-area faces: move one vertex a tiny distance (exact collinearity test).
  Kernel::Collinear_3 collinear = Kernel().collinear_3_object();
  auto degenerate = [&](const Soup_triangle& f) { return collinear(points[f[0]], points[f[1]], points[f[2]]); };
  std::vector<std::size_t> bad;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (degenerate(faces[f])) bad.push_back(f);
  report.zero_area_faces = bad.size();
  std::vector<double> moved(points.size(), 0.0);
  if (options.separate_coincident_vertices && !bad.empty()) {
    std::vector<std::vector<std::size_t>> incident(points.size());
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::size_t v : faces[f]) incident[v].push_back(f);
    for (int round = 0; round < 10 && !bad.empty(); ++round) {
      const double factor = options.relative_displacement * std::ldexp(1.0, round);
      for (std::size_t f : bad) {
        if (!degenerate(faces[f])) continue;  // fixed by an earlier move this round
        const Soup_triangle& t = faces[f];
        // The vertex to move: the higher index of a coincident pair, else the middle one.
        std::size_t v = t[0];
        bool coincident = false;
        for (int c = 0; c < 3 && !coincident; ++c)
          if (points[t[c]] == points[t[(c + 1) % 3]]) {
            v = std::max(t[c], t[(c + 1) % 3]);
            coincident = true;
          }
        if (!coincident)
          for (int c = 0; c < 3; ++c) {
            const Soup_point& p = points[t[c]];
            if ((points[t[(c + 1) % 3]] - p) * (points[t[(c + 2) % 3]] - p) <= 0) v = t[c];
          }
        // Towards the centroid of the neighbours not at the same place; step ~ its edges.
        Kernel::Vector_3 sum(0, 0, 0);
        double length = 0;
        int count = 0;
        for (std::size_t g : incident[v])
          for (std::size_t w : faces[g])
            if (w != v && points[w] != points[v]) {
              sum = sum + (points[w] - points[v]);
              length += std::sqrt(CGAL::to_double((points[w] - points[v]).squared_length()));
              ++count;
            }
        if (count == 0 || sum.squared_length() == 0) continue;
        const double step = factor * length / count;
        const Kernel::Vector_3 d = sum / std::sqrt(sum.squared_length()) * step;
        points[v] = points[v] + d;
        moved[v] += step;
      }
      std::vector<std::size_t> still;
      for (std::size_t f = 0; f < faces.size(); ++f)  // a move can degenerate a neighbour
        if (degenerate(faces[f])) still.push_back(f);
      bad.swap(still);
    }
    for (std::size_t v = 0; v < moved.size(); ++v)
      if (moved[v] > 0) {
        report.displaced_vertices.push_back(static_cast<int>(v));
        report.max_displacement = std::max(report.max_displacement, moved[v]);
      }
  }
  report.zero_area_faces_left = bad.size();

  // 4. Topology of the result.
  std::vector<char> used(points.size(), 0);
  for (const Soup_triangle& f : faces)
    for (std::size_t v : f) used[v] = 1;
  report.isolated_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  report.euler_characteristic = static_cast<long>(points.size() - report.isolated_vertices) -
                                static_cast<long>(edges.edges) + static_cast<long>(faces.size());
  report.polygon_mesh = reorienting ? internal::is_oriented_manifold_soup(faces, points.size()) : oriented_manifold;
  std::vector<std::size_t> component_of;
  if (report.polygon_mesh) {
    report.connected_components = internal::face_components(faces, points.size(), component_of);
    report.closed = report.boundary_edges == 0;
  }
  // 2b. Each component keeps the orientation most of its input faces had.
  if (reorienting && report.polygon_mesh && !report.reversed_faces.empty()) {
    std::vector<char> reversed(faces.size(), 0);
    for (int f : report.reversed_faces) reversed[std::size_t(f)] = 1;
    std::vector<std::size_t> size(report.connected_components, 0), reversed_size(report.connected_components, 0);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      ++size[component_of[f]];
      reversed_size[component_of[f]] += std::size_t(reversed[f]);
    }
    report.reversed_faces.clear();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (2 * reversed_size[component_of[f]] > size[component_of[f]]) {
        std::reverse(faces[f].begin(), faces[f].end());  // as orient_polygon_soup reverses: a reversed face is restored
        reversed[f] = !reversed[f];
      }
      if (reversed[f]) report.reversed_faces.push_back(static_cast<int>(f));
    }
  }
  // 2c. Outward: a positive enclosed volume (sum of signed tetrahedra to the origin).
  if (options.orient && options.orient_outward && report.closed) {
    double volume = 0;
    for (const Soup_triangle& f : faces)
      volume += CGAL::to_double(CGAL::scalar_product(
                    points[f[0]] - CGAL::ORIGIN,
                    CGAL::cross_product(points[f[1]] - CGAL::ORIGIN, points[f[2]] - CGAL::ORIGIN))) / 6;
    if (volume < 0) {
      report.reversed_all = true;
      for (Soup_triangle& f : faces) std::swap(f[1], f[2]);
    }
  }
  if (options.count_self_intersections && report.polygon_mesh) {
    Mesh mesh;
    Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    Polygon_mesh_processing::self_intersections<Parallel_if_available_tag>(mesh, std::back_inserter(pairs));
    report.self_intersections_counted = true;
    report.self_intersecting_pairs = pairs.size();
  }

  auto say = [&](const std::string& m) { report.messages.push_back(name + ": " + m); };
  const auto three_digits = [](double x) {
    std::ostringstream out;
    out << std::setprecision(3) << x;
    return out.str();
  };
  if (!report.removed_faces.empty())
    say("removed " + n(report.removed_faces.size()) + " faces with a repeated vertex (the faces after them renumbered)");
  if (!report.reversed_faces.empty())
    say("reversed " + n(report.reversed_faces.size()) + " faces oriented against their neighbours");
  if (report.reversed_all) say("reversed all faces to orient the closed surface outward");
  if (!report.duplicated_vertices.empty())
    say("duplicated " + n(report.duplicated_vertices.size()) +
        " pinched vertices to orient the surface: the vertex count grew to " + n(points.size()) +
        " (see duplicated_vertices for the mapping)");
  if (!report.displaced_vertices.empty())
    say("found " + n(report.zero_area_faces) + " zero-area faces; moved " + n(report.displaced_vertices.size()) +
        " vertices by at most " + three_digits(report.max_displacement) +
        " to give them an area");
  report.repair_messages = report.messages.size();
  if (report.zero_area_faces_left) say(n(report.zero_area_faces_left) + " zero-area faces remain");
  if (report.boundary_edges) say("open: " + n(report.boundary_edges) + " boundary edges");
  if (report.non_manifold_edges)
    say("non-manifold: " + n(report.non_manifold_edges) + " edges with more than two faces (the first joins vertices " +
        std::to_string(report.first_non_manifold_edge.first) + " and " +
        std::to_string(report.first_non_manifold_edge.second) + ")");
  if (!report.polygon_mesh) say("not a manifold polygon mesh (non-manifold edges or vertices)");
  if (report.connected_components > 1) say(n(report.connected_components) + " connected components");
  if (report.isolated_vertices) say(n(report.isolated_vertices) + " vertices in no face (kept)");
  if (report.self_intersecting_pairs)
    say(n(report.self_intersecting_pairs) + " pairs of self-intersecting faces (tolerated)");

  if (options.require_closed && (!report.polygon_mesh || !report.closed))
    throw Invalid_input(name + ": a closed manifold triangle surface is required, but it is " +
                        (report.polygon_mesh ? "open (" + n(report.boundary_edges) + " boundary edges)"
                                             : std::string("not manifold (") + n(report.non_manifold_edges) +
                                                   " non-manifold edges)"));
  return report;
}

}  // namespace IO
}  // namespace Deformable_shape_analysis
}  // namespace CGAL

#endif
