// SPDX-License-Identifier: LGPL-3.0-or-later
// Dual contouring of a scalar volume (Ju, Losasso, Schaefer, Warren 2002), the library's
// isosurface extractor and the codec's reference surface.
//
// One vertex per surface patch of each crossed grid cell (one per heterogeneous cell except
// in ambiguous cells, see internal/Cell_tables.h), placed at the minimizer of the QEF
//   E(x) = sum_e (n_e . (x - p_e))^2
// over the cell's crossed edges e of that patch, where p_e is the linear-interpolation
// crossing of the signed field f and n_e its normalized central-difference gradient there.
// The minimizer is taken relative to the mass point m = mean p_e with a truncated
// pseudo-inverse (eigenvalues below 1% of the largest dropped), and clamped to the cell.
// Each crossed lattice edge gives a quad of the four cells around it, oriented from inside
// to outside and split along its shorter diagonal. The mesh is closed, manifold and outward
// oriented for any sign grid (its lattice boundary is outside by construction).
// Coordinates: lattice units (sample (i,j,k) at (i+1, j+1, k+1)) before to_world().
// Complexity: O(crossed cells * log) after one pass over the grid rows.
#ifndef CGAL_ISOSURFACE_COMPRESSION_DUAL_CONTOURING_H
#define CGAL_ISOSURFACE_COMPRESSION_DUAL_CONTOURING_H

#include <CGAL/Isosurface_compression/Sign_grid.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/internal/Contouring.h>

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {

/// QEF vertex positions (lattice units) of the grid cells `cells`, in for_each_cell_vertex
/// order (cells in the given order, then patches).
inline std::vector<std::array<double, 3>> qef_positions(const Signed_field& f,
                                                        const Sign_grid& g,
                                                        const std::vector<Cell_key>& cells) {
  using internal::Vec3;
  const internal::Cell_tables& t = internal::cell_tables();
  auto gradient = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    return Eigen::Vector3d(f(x + 1, y, z) - f(x - 1, y, z), f(x, y + 1, z) - f(x, y - 1, z),
                           f(x, y, z + 1) - f(x, y, z - 1));
  };
  std::vector<Vec3> out;
  out.reserve(cells.size());
  internal::for_each_cell_vertex(
      g, cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>& o, unsigned config,
                       unsigned patch) {
        Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
        Eigen::Vector3d atb = Eigen::Vector3d::Zero(), mass = Eigen::Vector3d::Zero();
        int count = 0;
        for (unsigned e = 0; e < 12; ++e) {
          if (t.patch_of_edge[config][e] != int(patch)) continue;
          const auto c = internal::edge_corners(e);
          std::int64_t a[3], b[3];
          for (unsigned k = 0; k < 3; ++k) {
            a[k] = o[k] + ((c[0] >> k) & 1u);
            b[k] = o[k] + ((c[1] >> k) & 1u);
          }
          const double fa = f(a[0], a[1], a[2]), fb = f(b[0], b[1], b[2]);
          const double s = std::clamp(fa / (fa - fb), 0.0, 1.0);
          const Eigen::Vector3d pa{double(a[0]), double(a[1]), double(a[2])};
          const Eigen::Vector3d pb{double(b[0]), double(b[1]), double(b[2])};
          const Eigen::Vector3d p = pa + s * (pb - pa);
          Eigen::Vector3d n = (1 - s) * gradient(a[0], a[1], a[2]) + s * gradient(b[0], b[1], b[2]);
          mass += p;
          ++count;
          if (n.norm() > 0) {
            n.normalize();
            ata += n * n.transpose();
            atb += n * n.dot(p);
          }
        }
        mass /= count;
        atb -= ata * mass;  // the QEF relative to the mass point
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(ata);
        const Eigen::Vector3d lambda = eig.eigenvalues();
        const double cut = 0.01 * lambda.maxCoeff();
        Eigen::Vector3d x = mass;
        for (int i = 0; i < 3; ++i)
          if (lambda[i] > cut && lambda[i] > 0) {
            const Eigen::Vector3d v = eig.eigenvectors().col(i);
            x += v * (v.dot(atb) / lambda[i]);
          }
        Vec3 r;
        for (int k = 0; k < 3; ++k) r[k] = std::clamp(x[k], double(o[k]), double(o[k]) + 1.0);
        out.push_back(r);
      });
  return out;
}

/// Maps lattice coordinates to world coordinates: (p - 1) * spacing (sample (0,0,0) at 0).
inline void to_world(Triangle_soup& soup, const std::array<double, 3>& spacing) {
  for (auto& p : soup.points)
    for (int k = 0; k < 3; ++k) p[k] = (p[k] - 1.0) * spacing[k];
}

/// The dual-contouring isosurface of `volume` at `isovalue`, in world coordinates.
/// Throws Invalid_input for unusable volumes; an isovalue outside the data range gives an
/// empty mesh (Inside::above, isovalue >= max) or the box around the data.
inline Triangle_soup extract_isosurface(const Scalar_grid& volume, double isovalue,
                                        Inside inside = Inside::above) {
  const Signed_field f(volume, isovalue, inside);
  const Sign_grid g = f.sign_grid();
  const std::vector<Cell_key> cells = heterogeneous_grid_cells(g);
  Triangle_soup soup = internal::contour_cells(g, cells, 1, qef_positions(f, g, cells));
  to_world(soup, volume.spacing);
  return soup;
}

/// Fills a model of MutableFaceGraph (e.g. CGAL::Surface_mesh) with a soup. A dual-contouring
/// soup is a polygon mesh except where two patches of neighbouring cells share two segments of
/// an ambiguous face (a tunnel thinner than a voxel): their two vertices are then joined by two
/// edges. Such soups go through CGAL's orient_polygon_soup, which duplicates the points
/// involved. Returns the number of points so duplicated (0 for a manifold soup).
template <class PolygonMesh>
std::size_t to_polygon_mesh(const Triangle_soup& soup, PolygonMesh& mesh) {
  using Point = typename boost::property_traits<typename boost::property_map<
      PolygonMesh, CGAL::vertex_point_t>::type>::value_type;
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::vector<std::size_t>> faces;
  faces.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles) faces.push_back({t[0], t[1], t[2]});
  const std::size_t before = points.size();
  if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(faces))
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, faces);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
  return points.size() - before;
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
