// SPDX-License-Identifier: LGPL-3.0-or-later
// Synthetic meshes and helpers shared by the tests.
#ifndef DEFORMABLE_SHAPES_TEST_FIXTURES_H
#define DEFORMABLE_SHAPES_TEST_FIXTURES_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace fixtures {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Polyhedron = CGAL::Polyhedron_3<Kernel>;
using CGAL::Surface_mesh_flows::Face_matrix;
using CGAL::Surface_mesh_flows::Vertex_matrix;

struct Matrices {
  Vertex_matrix V;
  Face_matrix F;
};

/// Icosahedron subdivided `levels` times (each level splits every triangle into 4), projected
/// onto the sphere of radius `radius` about `center`; outward orientation.
inline Matrices icosphere(int levels, double radius = 1.0,
                          Eigen::RowVector3d center = Eigen::RowVector3d::Zero()) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::RowVector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                       {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                       {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto& tri : f) {
      int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  Matrices m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(i) = center + radius * v[i];
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(i) << f[i][0], f[i][1], f[i][2];
  return m;
}

/// An irregular closed mesh: icosphere(levels) scaled per axis, perturbed by N(0, noise^2) per
/// coordinate (reproducible from the seed) and moved by `shift`.
inline Matrices deformed_icosphere(int levels, const Eigen::RowVector3d& axis_scale, double noise,
                                   unsigned seed, const Eigen::RowVector3d& shift);

/// A Surface_mesh (or any MutableFaceGraph) with the given vertices and faces.
template <class PolygonMesh = Mesh>
PolygonMesh to_mesh(const Matrices& m) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) points.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  for (Eigen::Index i = 0; i < m.F.rows(); ++i)
    polygons.push_back({std::size_t(m.F(i, 0)), std::size_t(m.F(i, 1)), std::size_t(m.F(i, 2))});
  PolygonMesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return mesh;
}

/// A field with independent N(0, sigma^2) entries, reproducible from the seed.
inline Vertex_matrix random_field(Eigen::Index rows, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, sigma);
  Vertex_matrix v(rows, 3);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int c = 0; c < 3; ++c) v(i, c) = n(rng);
  return v;
}

inline Matrices deformed_icosphere(int levels, const Eigen::RowVector3d& axis_scale, double noise,
                                   unsigned seed, const Eigen::RowVector3d& shift) {
  Matrices m = icosphere(levels);
  m.V = m.V * axis_scale.asDiagonal();
  m.V += random_field(m.V.rows(), noise, seed);
  m.V.rowwise() += shift;
  return m;
}

/// A rotation by `degrees` about a normalized axis.
inline Eigen::Matrix3d rotation(double degrees, Eigen::Vector3d axis) {
  return Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
}

/// X R^T + t (applies x -> R x + t to every row).
inline Vertex_matrix rigidly_moved(const Vertex_matrix& X, const Eigen::Matrix3d& R,
                                   const Eigen::RowVector3d& t) {
  Vertex_matrix Y = X * R.transpose();
  return Y.rowwise() + t;
}

/// <u, v>_M = sum_i M_ii u_i . v_i
inline double mass_inner(const CGAL::Surface_mesh_flows::Discrete_geometry& g, const Vertex_matrix& u,
                         const Vertex_matrix& v) {
  return (g.mass().asDiagonal() * u).cwiseProduct(v).sum();
}

/// |a - b| / |b| (Frobenius norms).
inline double relative_error(const Vertex_matrix& a, const Vertex_matrix& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

/// A flow visitor that records the energy after every accepted step.
struct Energy_recorder {
  std::vector<double>* energies;
  bool operator()(const CGAL::Surface_mesh_flows::Flow_step& s) const {
    energies->push_back(s.energy);
    return true;
  }
};

/// Path of one of CGAL's sample meshes (Debian libcgal-demo), or "" when not installed.
inline std::string cgal_sample_mesh(const std::string& name) {
  const std::string path = std::string(CGAL_SAMPLE_MESH_DIR) + "/" + name;
  return std::filesystem::exists(path) ? path : std::string();
}

/// Path of a file under ../shared/data, or "" when absent.
inline std::string shared_data(const std::string& relative) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/" + relative;
  return std::filesystem::exists(path) ? path : std::string();
}

}  // namespace fixtures

#endif
