// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_FOLDED_SPHERE_H
#define CGAL_CORTICAL_SURFACE_MATCHING_FOLDED_SPHERE_H

#include <CGAL/Cortical_surface_matching/internal/Located_mesh.h>
#include <CGAL/Surface_mesh_flows/mesh_matrices.h>

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/boost/graph/generators.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {

/// Settings of `make_folded_sphere()`.
struct Folded_sphere_options {
  int subdivisions = 4;  ///< Loop subdivisions of the icosahedron: 10 * 4^n + 2 vertices (4: 2562)
  double radius = 50;    ///< of the sphere, before the grooves
  int grooves = 12;      ///< sulcus-like grooves, each an arc of a great circle
  double depth = 0.15;   ///< groove depth relative to the radius
  double width = 0.12;   ///< groove half-width (radians)
  int regions = 8;       ///< labels 1..regions: the Voronoi cells of random directions
  unsigned seed = 1;
};

/// A synthetic "folded" closed surface with a parcellation, for demos and tests: a subdivided
/// icosahedron on the sphere of radius R, pushed in along `grooves` random arcs,
///   r(p) = R (1 - depth sum_k exp(-(p.n_k)^2 / width^2) max(0, p.c_k)^2)
/// (n_k the arc's plane normal, c_k its middle direction, p the unit direction), and one label
/// per vertex (the nearest of `regions` random directions). Cost O(P (grooves + regions)).
struct Folded_sphere {
  Surface_mesh_flows::Vertex_matrix positions;
  Surface_mesh_flows::Face_matrix faces;
  std::vector<int> labels;
};

inline Folded_sphere make_folded_sphere(const Folded_sphere_options& o = Folded_sphere_options()) {
  if (o.subdivisions < 0 || o.subdivisions > 7 || o.grooves < 0 || o.regions < 1 || !(o.radius > 0))
    throw Surface_mesh_flows::Invalid_input("make_folded_sphere: options out of range");
  internal::Mesh mesh;
  make_icosahedron(mesh, internal::Kernel::Point_3(0, 0, 0), 1.0);
  if (o.subdivisions > 0)
    Subdivision_method_3::Loop_subdivision(mesh, parameters::number_of_iterations(o.subdivisions));
  Folded_sphere out;
  Surface_mesh_flows::extract_mesh_matrices(mesh, out.positions, out.faces);
  std::mt19937 random(o.seed);
  std::normal_distribution<double> normal;
  auto direction = [&] { return Eigen::RowVector3d(normal(random), normal(random), normal(random)).normalized(); };
  std::vector<Eigen::RowVector3d> n, c, seeds;
  for (int k = 0; k < o.grooves; ++k) {
    n.push_back(direction());
    const Eigen::RowVector3d d = direction();
    c.push_back((d - d.dot(n.back()) * n.back()).normalized());  // in the arc's plane
  }
  for (int k = 0; k < o.regions; ++k) seeds.push_back(direction());
  out.labels.resize(std::size_t(out.positions.rows()));
  for (Eigen::Index i = 0; i < out.positions.rows(); ++i) {
    const Eigen::RowVector3d p = out.positions.row(i).normalized();
    double in = 0;
    for (int k = 0; k < o.grooves; ++k) {
      const double along = std::max(0.0, p.dot(c[std::size_t(k)]));
      in += std::exp(-std::pow(p.dot(n[std::size_t(k)]) / o.width, 2)) * along * along;
    }
    out.positions.row(i) = o.radius * (1 - o.depth * std::min(in, 2.0)) * p;
    int best = 0;
    for (int k = 1; k < o.regions; ++k)
      if (p.dot(seeds[std::size_t(k)]) > p.dot(seeds[std::size_t(best)])) best = k;
    out.labels[std::size_t(i)] = best + 1;
  }
  return out;
}

/// A rigid motion plus a smooth random warp of space applied to `X` (P x 3):
///   x' = R(x) + t + amplitude sum_{a=1..3} e_a sin(w_a . x + phi_a)
/// with R a rotation by `degrees` about a random axis, |t| = `translation`, and random
/// frequency vectors w_a of length 2 pi / `wavelength`. Known answer: row i of the result is
/// where vertex i goes. Cost O(P).
inline Surface_mesh_flows::Vertex_matrix warped(const Surface_mesh_flows::Vertex_matrix& X, double degrees,
                                                double translation, double amplitude, double wavelength,
                                                unsigned seed = 2) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> phase(0, 6.283185307179586);
  auto direction = [&] { return Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized(); };
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * 3.141592653589793 / 180, direction()).toRotationMatrix();
  const Eigen::RowVector3d t = translation * direction().transpose();
  const Eigen::RowVector3d c = X.colwise().mean();
  Eigen::Matrix3d w;
  Eigen::Vector3d phi;
  for (int a = 0; a < 3; ++a) {
    w.row(a) = 6.283185307179586 / wavelength * direction().transpose();
    phi(a) = phase(random);
  }
  Surface_mesh_flows::Vertex_matrix out(X.rows(), 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::Vector3d x = X.row(i).transpose();
    Eigen::Vector3d u;
    for (int a = 0; a < 3; ++a) u(a) = amplitude * std::sin(w.row(a).dot(x) + phi(a));
    out.row(i) = (R * (x - c.transpose() + u)).transpose() + c + t;
  }
  return out;
}

}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
