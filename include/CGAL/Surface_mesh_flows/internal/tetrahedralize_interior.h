// SPDX-License-Identifier: LGPL-3.0-or-later
// The interior of a closed triangle surface tetrahedralized by TetGen, the surface kept as it is,
// with the input checked first so that TetGen never sees a surface it cannot handle.
#ifndef CGAL_SURFACE_MESH_FLOWS_INTERNAL_TETRAHEDRALIZE_INTERIOR_H
#define CGAL_SURFACE_MESH_FLOWS_INTERNAL_TETRAHEDRALIZE_INTERIOR_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

#include <array>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {
namespace internal {

using Tetrahedron_matrix = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// The tetrahedral mesh of a surface's interior: the P surface vertices first (unchanged, in
/// order), then the interior (Steiner) vertices; tetrahedra as rows of 4 vertex indices.
struct Interior_tetrahedralization {
  Vertex_matrix points;
  Tetrahedron_matrix tetrahedra;
};

/// Why the surface (V, F) cannot bound a volume, or an empty string: every edge must be shared
/// by exactly two faces with opposite orientations (closed, manifold, consistently oriented),
/// and no two faces may intersect (CGAL PMP's exact test).
inline std::string closed_surface_problem(const Vertex_matrix& V, const Face_matrix& F) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{F(f, k), F(f, (k + 1) % 3)}];
  for (const auto& [e, n] : directed) {
    const auto opposite = directed.find({e.second, e.first});
    if (n != 1 || opposite == directed.end() || opposite->second != 1) {
      std::ostringstream os;
      os << "the surface is not closed (edge " << e.first << "-" << e.second << " is "
         << (opposite == directed.end() ? "a boundary edge" : "shared by more than two faces or misoriented") << ")";
      return os.str();
    }
  }
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> points;
  for (Eigen::Index i = 0; i < V.rows(); ++i) points.emplace_back(V(i, 0), V(i, 1), V(i, 2));
  std::vector<std::array<std::size_t, 3>> polygons;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    polygons.push_back({std::size_t(F(f, 0)), std::size_t(F(f, 1)), std::size_t(F(f, 2))});
  CGAL::Surface_mesh<K::Point_3> mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (CGAL::Polygon_mesh_processing::does_self_intersect(mesh)) return "the surface intersects itself";
  return {};
}

/// Tetrahedralizes the interior of the closed surface (V, F) with TetGen, switches
/// `pYzQ` (a piecewise linear complex, no Steiner point on the surface, zero-based, quiet) plus
/// `q<quality>` (radius-edge ratio bound; TetGen needs >= 1) and `a<max_volume>` when
/// max_volume > 0. Throws Invalid_input, naming the reason, for a surface that is not closed,
/// self-intersects, or that TetGen cannot tetrahedralize under these switches.
inline Interior_tetrahedralization tetrahedralize_interior(const Vertex_matrix& V, const Face_matrix& F,
                                                           double quality, double max_volume) {
  const std::string suggestion = "; use a surface prior (isometric, rigid, articulated) for this template";
  if (V.rows() < 4 || F.rows() < 4) throw Invalid_input("volumetric prior: the template has too few faces to bound a volume" + suggestion);
  if (const std::string problem = closed_surface_problem(V, F); !problem.empty())
    throw Invalid_input("volumetric prior: the template cannot be tetrahedralized: " + problem + suggestion);
  if (!(quality >= 1) || !(max_volume >= 0))
    throw Invalid_input("volumetric prior: the tetrahedron quality bound must be >= 1 and the volume bound >= 0");
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(V.rows());
  in.pointlist = new REAL[3 * V.rows()];
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = V(i, c);
  in.numberoffacets = int(F.rows());
  in.facetlist = new tetgenio::facet[F.rows()];
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    facet.numberofholes = 0;
    facet.holelist = nullptr;
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3]{F(f, 0), F(f, 1), F(f, 2)};
  }
  std::ostringstream switches;
  switches.precision(17);
  switches << "pYzQq" << quality;
  if (max_volume > 0) switches << "a" << max_volume;
  std::string s = switches.str();
  try {
    tetrahedralize(s.data(), &in, &out);
  } catch (int code) {  // TetGen's library mode reports its failures by throwing an int
    throw Invalid_input("volumetric prior: TetGen could not tetrahedralize the template (error " +
                        std::to_string(code) + ", switches " + s + ")" + suggestion);
  }
  if (out.numberofpoints < V.rows() || out.numberoftetrahedra <= 0 || out.numberofcorners != 4)
    throw Invalid_input("volumetric prior: TetGen did not keep the template's vertices (switches " + s + ")" + suggestion);
  Interior_tetrahedralization t;
  t.points.resize(out.numberofpoints, 3);
  for (int i = 0; i < out.numberofpoints; ++i)
    for (int c = 0; c < 3; ++c) t.points(i, c) = out.pointlist[3 * i + c];
  if ((t.points.topRows(V.rows()) - V).cwiseAbs().maxCoeff() > 0)
    throw Invalid_input("volumetric prior: TetGen moved or reordered the template's vertices (switches " + s + ")" + suggestion);
  t.tetrahedra.resize(out.numberoftetrahedra, 4);
  for (int k = 0; k < out.numberoftetrahedra; ++k)
    for (int c = 0; c < 4; ++c) t.tetrahedra(k, c) = out.tetrahedronlist[4 * k + c];
  return t;
}

}  // namespace internal
}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
