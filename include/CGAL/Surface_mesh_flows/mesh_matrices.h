// SPDX-License-Identifier: LGPL-3.0-or-later
// Gathers a FaceListGraph into Eigen matrices (positions P x 3, faces F x 3) after checking the
// preconditions every flow relies on, and writes positions back.
#ifndef CGAL_SURFACE_MESH_FLOWS_MESH_MATRICES_H
#define CGAL_SURFACE_MESH_FLOWS_MESH_MATRICES_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// What `extract_mesh_matrices()` checks beyond the always-checked conditions (non-empty,
/// triangles only, finite coordinates, no zero-area face, manifold vertices).
struct Mesh_requirements {
  bool closed = false;  ///< every edge has two incident faces
};

/// Fills `V` (P x 3) and `F` (#faces x 3) from `mesh`; row i of V is the vertex with index i in
/// the vertex index map. Throws `Invalid_input` naming the first violated condition.
///
/// \tparam TriangleMesh a model of `FaceListGraph` and `VertexListGraph`
/// \param np optional `vertex_point_map`, `vertex_index_map`, `geom_traits` (for the exact
///        collinearity test of zero-area faces)
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void extract_mesh_matrices(const TriangleMesh& mesh, Vertex_matrix& V, Face_matrix& F,
                           const Mesh_requirements& requirements = Mesh_requirements(),
                           const NamedParameters& np = parameters::default_values()) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using GT = typename GetGeomTraits<TriangleMesh, NamedParameters>::type;
  auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point),
                              get_const_property_map(vertex_point, mesh));
  auto vim = CGAL::get_initialized_vertex_index_map(mesh, np);
  GT traits = choose_parameter<GT>(get_parameter(np, internal_np::geom_traits));

  const std::size_t nv = static_cast<std::size_t>(num_vertices(mesh));
  const std::size_t nf = static_cast<std::size_t>(num_faces(mesh));
  if (nv == 0 || nf == 0) throw Invalid_input("the mesh is empty (no vertices or no faces)");

  V.resize(nv, 3);
  for (auto v : vertices(mesh)) {
    const auto& p = get(vpm, v);
    const std::size_t i = get(vim, v);
    for (int c = 0; c < 3; ++c) {
      const double x = CGAL::to_double(p[c]);
      if (!std::isfinite(x))
        throw Invalid_input("vertex " + std::to_string(i) + " has a non-finite coordinate");
      V(i, c) = x;
    }
  }

  F.resize(nf, 3);
  std::size_t row = 0;
  for (auto f : faces(mesh)) {
    int k = 0;
    for (auto h : halfedges_around_face(halfedge(f, mesh), mesh)) {
      if (k < 3) F(row, k) = static_cast<int>(get(vim, target(h, mesh)));
      ++k;
    }
    if (k != 3)
      throw Invalid_input("face " + std::to_string(row) + " has " + std::to_string(k) +
                          " vertices; only triangle meshes are supported (triangulate it "
                          "first, e.g. with Polygon_mesh_processing::triangulate_faces)");
    if (traits.collinear_3_object()(get(vpm, target(halfedge(f, mesh), mesh)),
                                    get(vpm, target(next(halfedge(f, mesh), mesh), mesh)),
                                    get(vpm, source(halfedge(f, mesh), mesh))))
      throw Invalid_input("face " + std::to_string(row) + " has zero area (degenerate)");
    ++row;
  }

  // One linear pass: is_non_manifold_vertex() visits every halfedge of the mesh per call.
  std::vector<typename boost::graph_traits<TriangleMesh>::halfedge_descriptor> pinched;
  Polygon_mesh_processing::non_manifold_vertices(mesh, std::back_inserter(pinched));
  if (!pinched.empty()) {
    std::size_t first = get(vim, target(pinched.front(), mesh));
    for (auto h : pinched) first = std::min<std::size_t>(first, get(vim, target(h, mesh)));
    throw Invalid_input("vertex " + std::to_string(first) + " is non-manifold");
  }
  for (auto h : halfedges(mesh))
    if (is_border(h, mesh)) {
      if (requirements.closed)
        throw Invalid_input("the mesh is open (it has a boundary) but a closed mesh is required");
      break;
    }
}

/// Writes the rows of `V` to the points of `mesh` (row i to the vertex with index i).
/// \param np optional `vertex_point_map`, `vertex_index_map`
template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
void write_positions(const Vertex_matrix& V, TriangleMesh& mesh,
                     const NamedParameters& np = parameters::default_values()) {
  using parameters::choose_parameter;
  using parameters::get_parameter;
  auto vpm = choose_parameter(get_parameter(np, internal_np::vertex_point),
                              get_property_map(vertex_point, mesh));
  auto vim = CGAL::get_initialized_vertex_index_map(mesh, np);
  using Point = typename boost::property_traits<decltype(vpm)>::value_type;
  for (auto v : vertices(mesh)) {
    const std::size_t i = get(vim, v);
    put(vpm, v, Point(V(i, 0), V(i, 1), V(i, 2)));
  }
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
