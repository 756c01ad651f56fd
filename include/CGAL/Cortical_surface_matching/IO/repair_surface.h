// SPDX-License-Identifier: LGPL-3.0-or-later
// Repairs the artefacts real cortical surfaces carry (faces oriented against their neighbours,
// zero-area faces from coincident vertices) while keeping the vertex indexing, and reports
// what was repaired or tolerated (open or non-manifold parts, self-intersections).
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_REPAIR_SURFACE_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_REPAIR_SURFACE_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>
#include <CGAL/Cortical_surface_matching/IO/internal/Soup_topology.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cstddef>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

/// What `repair_surface()` does. Defaults: orient, separate coincident vertices, count
/// self-intersections, accept open surfaces.
struct Repair_options {
  /// Make the face orientation consistent (CGAL `orient_polygon_soup`, which reverses the
  /// faces that disagree with the first face's component and duplicates a vertex only where the
  /// surface is pinched), then, on a closed surface, outward (positive enclosed volume).
  bool orient = true;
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

/// What `repair_surface()` did and found. `messages` has one human-readable line per repair or
/// tolerated problem (empty for a clean surface), for a tool to print as warnings.
struct Repair_report {
  std::size_t input_vertices = 0, input_faces = 0;
  std::vector<int> removed_faces;      ///< input faces with a repeated vertex index (removed)
  std::vector<int> reversed_faces;     ///< faces (after removal) reversed to agree with neighbours
  bool reversed_all = false;           ///< all faces reversed to make the closed surface outward
  /// Vertices appended by the orientation where the surface is pinched: (new index, original
  /// index). Empty means the vertex indexing is unchanged.
  std::vector<std::pair<int, int>> duplicated_vertices;
  std::vector<int> displaced_vertices;  ///< vertices moved to give zero-area faces an area
  double max_displacement = 0;          ///< largest such move (input units, mm)
  std::size_t zero_area_faces = 0;       ///< found in the input
  std::size_t zero_area_faces_left = 0;  ///< after the repair (0 unless separation is off or failed)
  std::size_t boundary_edges = 0;        ///< edges with one face
  std::size_t non_manifold_edges = 0;    ///< edges with more than two faces
  std::size_t isolated_vertices = 0;     ///< vertices in no face (kept: indexing)
  std::size_t connected_components = 0;
  long euler_characteristic = 0;  ///< V - E + F over the vertices in faces (2 for a sphere)
  bool polygon_mesh = false;      ///< CGAL can build a manifold, oriented polygon mesh of it
  bool closed = false;            ///< polygon_mesh and no boundary edge
  bool self_intersections_counted = false;
  std::size_t self_intersecting_pairs = 0;
  std::vector<std::string> messages;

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

/// Repairs `s` in place and reports (see `Repair_options` for each step):
/// 1. faces with a repeated vertex index are removed (face indices after it shift);
/// 2. orientation made consistent, then outward on a closed surface (signed volume > 0);
/// 3. zero-area faces given an area by moving single vertices (vertex count unchanged);
/// 4. topology checked: boundary and non-manifold edges, components, Euler characteristic,
///    whether CGAL can build a polygon mesh; self-intersections counted.
/// Vertex rows are never reordered or merged; only a pinched (non-manifold) vertex can be
/// duplicated by step 2, reported in `duplicated_vertices`.
/// Throws `Invalid_input` (message starting with `name`) on a NaN coordinate, a face out of
/// range, or, with `require_closed`, a surface that is open or not a manifold polygon mesh.
/// Cost O(n log n) plus the self-intersection test (O(m log m) with an AABB tree).
inline Repair_report repair_surface(Surface& s, const Repair_options& options = {},
                                    const std::string& name = "surface") {
  using Kernel = Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Surface_mesh_flows::Invalid_input;
  try {
    internal::check_surface(s, name);
  } catch (const Io_error& e) {
    throw Invalid_input(e.what());
  }
  Repair_report report;
  report.input_vertices = s.number_of_vertices();
  report.input_faces = s.number_of_faces();

  // 1. Faces with a repeated index cannot be given an area by moving vertices.
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(s.number_of_faces());
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const int a = s.faces(f, 0), b = s.faces(f, 1), c = s.faces(f, 2);
    if (a == b || b == c || c == a) report.removed_faces.push_back(static_cast<int>(f));
    else faces.push_back({{std::size_t(a), std::size_t(b), std::size_t(c)}});
  }
  std::vector<Point> points;
  points.reserve(s.number_of_vertices());
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    points.emplace_back(s.vertices(i, 0), s.vertices(i, 1), s.vertices(i, 2));

  // 2a. Consistent orientation.
  if (options.orient && !internal::is_oriented_manifold_soup(faces, points.size())) {
    internal::Orientation_recorder recorder;
    recorder.report = &report;
    Polygon_mesh_processing::orient_polygon_soup(points, faces, parameters::visitor(recorder));
  }

  // Edge incidences, boundary and non-manifold edges.
  std::vector<std::uint64_t> edge_keys;
  edge_keys.reserve(faces.size() * 3);
  for (const auto& f : faces)
    for (int c = 0; c < 3; ++c) edge_keys.push_back(internal::edge_key(int(f[c]), int(f[(c + 1) % 3])));
  std::sort(edge_keys.begin(), edge_keys.end());
  std::size_t number_of_edges = 0;
  for (std::size_t i = 0; i < edge_keys.size();) {
    std::size_t j = i;
    while (j < edge_keys.size() && edge_keys[j] == edge_keys[i]) ++j;
    if (j - i == 1) ++report.boundary_edges;
    else if (j - i > 2) ++report.non_manifold_edges;
    ++number_of_edges;
    i = j;
  }

  // 3. Zero-area faces: move one vertex a tiny distance (exact collinearity test).
  Kernel::Collinear_3 collinear = Kernel().collinear_3_object();
  auto degenerate = [&](const std::array<std::size_t, 3>& f) {
    return collinear(points[f[0]], points[f[1]], points[f[2]]);
  };
  std::vector<std::vector<std::size_t>> incident(points.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t v : faces[f]) incident[v].push_back(f);
  std::vector<std::size_t> bad;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (degenerate(faces[f])) bad.push_back(f);
  report.zero_area_faces = bad.size();
  std::vector<double> moved(points.size(), 0.0);
  if (options.separate_coincident_vertices && !bad.empty()) {
    for (int round = 0; round < 10 && !bad.empty(); ++round) {
      const double factor = options.relative_displacement * std::ldexp(1.0, round);
      for (std::size_t f : bad) {
        if (!degenerate(faces[f])) continue;  // fixed by an earlier move this round
        const auto& t = faces[f];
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
            const auto& p = points[t[c]];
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

  // 4. Topology through CGAL's polygon mesh.
  std::vector<char> used(points.size(), 0);
  for (const auto& f : faces)
    for (std::size_t v : f) used[v] = 1;
  report.isolated_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  report.euler_characteristic = static_cast<long>(points.size() - report.isolated_vertices) -
                                static_cast<long>(number_of_edges) + static_cast<long>(faces.size());
  report.polygon_mesh = internal::is_oriented_manifold_soup(faces, points.size());
  Surface_mesh<Point> mesh;
  if (report.polygon_mesh) {
    Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
    auto component = mesh.add_property_map<Surface_mesh<Point>::Face_index, std::size_t>("f:cc", 0).first;
    report.connected_components = Polygon_mesh_processing::connected_components(mesh, component);
    report.closed = report.boundary_edges == 0;
  }
  // 2b. Outward: a positive enclosed volume (sum of signed tetrahedra to the origin).
  if (options.orient && report.closed) {
    double volume = 0;
    for (const auto& f : faces)
      volume += CGAL::to_double(CGAL::scalar_product(
                    points[f[0]] - CGAL::ORIGIN,
                    CGAL::cross_product(points[f[1]] - CGAL::ORIGIN, points[f[2]] - CGAL::ORIGIN))) / 6;
    if (volume < 0) {
      report.reversed_all = true;
      for (auto& f : faces) std::swap(f[1], f[2]);
    }
  }
  if (options.count_self_intersections && report.polygon_mesh) {
    std::vector<std::pair<Surface_mesh<Point>::Face_index, Surface_mesh<Point>::Face_index>> pairs;
    Polygon_mesh_processing::self_intersections<Parallel_if_available_tag>(mesh, std::back_inserter(pairs));
    report.self_intersections_counted = true;
    report.self_intersecting_pairs = pairs.size();
  }

  // Write back (rows appended for duplicated vertices).
  s.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) s.vertices(static_cast<Eigen::Index>(i), c) = points[i][c];
  s.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) s.faces(static_cast<Eigen::Index>(f), c) = static_cast<int>(faces[f][c]);

  auto say = [&](const std::string& m) { report.messages.push_back(name + ": " + m); };
  const auto n = [](std::size_t k) { return std::to_string(k); };
  if (!report.removed_faces.empty()) say("removed " + n(report.removed_faces.size()) + " faces with a repeated vertex");
  if (!report.reversed_faces.empty())
    say("reversed " + n(report.reversed_faces.size()) + " faces oriented against their neighbours");
  if (report.reversed_all) say("reversed all faces to orient the closed surface outward");
  if (!report.duplicated_vertices.empty())
    say("duplicated " + n(report.duplicated_vertices.size()) +
        " pinched vertices to orient the surface: the vertex count grew to " + n(points.size()) +
        " (see duplicated_vertices for the mapping)");
  if (report.zero_area_faces)
    say("found " + n(report.zero_area_faces) + " zero-area faces; moved " +
        n(report.displaced_vertices.size()) + " vertices by at most " +
        std::to_string(report.max_displacement) + " to give them an area");
  if (report.zero_area_faces_left) say(n(report.zero_area_faces_left) + " zero-area faces remain");
  if (report.boundary_edges) say("open: " + n(report.boundary_edges) + " boundary edges");
  if (report.non_manifold_edges) say("non-manifold: " + n(report.non_manifold_edges) + " edges with more than two faces");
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
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
