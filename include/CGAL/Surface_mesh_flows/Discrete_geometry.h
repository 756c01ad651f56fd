// SPDX-License-Identifier: LGPL-3.0-or-later
// The per-step geometry shared by energies and priors: positions, connectivity and the
// discrete operators, each computed once on first use and invalidated when positions change.
#ifndef CGAL_SURFACE_MESH_FLOWS_DISCRETE_GEOMETRY_H
#define CGAL_SURFACE_MESH_FLOWS_DISCRETE_GEOMETRY_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>
#include <CGAL/Surface_mesh_flows/angle_defect.h>
#include <CGAL/Surface_mesh_flows/cotangent_laplacian.h>
#include <CGAL/Surface_mesh_flows/lumped_mass.h>
#include <CGAL/Surface_mesh_flows/mesh_matrices.h>
#include <CGAL/Surface_mesh_flows/vertex_normals.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <optional>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Positions X (P x 3) and faces of a triangle mesh, with lazily cached quantities:
/// - `mass()`: diagonal of the lumped mass M (P), kind chosen at construction
/// - `cotangent_laplacian()`: L_d (P x P, negative semi-definite)
/// - `vertex_normals()`: unit area-weighted normals (P x 3)
/// - `angle_defect()`: integrated Gaussian curvature (P); `gaussian_curvature()` = defect / M_ii
/// - `mean_curvature_normal()`: K X = M^-1 L_d X, which is -2 H n (H > 0 on a convex surface,
///   n outward)
/// - `area()`, `volume()` (signed, enclosed; meaningful on closed meshes)
/// Connectivity (one-rings, edges, boundary flags) never changes. `set_positions()` drops the
/// cached quantities. Not thread-safe while quantities are being computed; concurrent const
/// reads of quantities already `require`d are safe.
class Discrete_geometry {
public:
  using Index = Eigen::Index;

  Discrete_geometry(Vertex_matrix positions, Face_matrix faces,
                    Mass_kind mass_kind = Mass_kind::barycentric)
      : X_(std::move(positions)), F_(std::move(faces)), mass_kind_(mass_kind) {
    if (X_.rows() == 0 || F_.rows() == 0) throw Invalid_input("the mesh is empty");
    if ((F_.array() < 0).any() || (F_.array() >= X_.rows()).any())
      throw Invalid_input("a face refers to a vertex index out of range");
    build_connectivity();
  }

  /// From any `FaceListGraph`, checking the preconditions (see `extract_mesh_matrices()`).
  template <class TriangleMesh, class NamedParameters = parameters::Default_named_parameters>
  static Discrete_geometry from_mesh(const TriangleMesh& mesh,
                                     const Mesh_requirements& requirements = {},
                                     const NamedParameters& np = parameters::default_values(),
                                     Mass_kind mass_kind = Mass_kind::barycentric) {
    Vertex_matrix V;
    Face_matrix F;
    extract_mesh_matrices(mesh, V, F, requirements, np);
    return Discrete_geometry(std::move(V), std::move(F), mass_kind);
  }

  Index number_of_vertices() const { return X_.rows(); }
  const Vertex_matrix& positions() const { return X_; }
  const Face_matrix& faces() const { return F_; }
  Mass_kind mass_kind() const { return mass_kind_; }

  /// Replaces the positions (same vertex count) and invalidates every cached quantity.
  void set_positions(const Vertex_matrix& X) {
    if (X.rows() != X_.rows())
      throw Invalid_input("set_positions: wrong number of vertices");
    X_ = X;
    invalidate();
  }

  const Vector& mass() const {
    if (!mass_) mass_ = lumped_mass(X_, F_, mass_kind_);
    return *mass_;
  }
  const Sparse_matrix& cotangent_laplacian() const {
    if (!laplacian_current_) {
      // the faces never change: later positions refill the first assembly's pattern
      if (laplacian_slots_) {
        laplacian_slots_->fill(X_, F_, laplacian_);
      } else {
        laplacian_ = Surface_mesh_flows::cotangent_laplacian(X_, F_);
        laplacian_slots_.emplace(laplacian_, F_);
      }
      laplacian_current_ = true;
    }
    return laplacian_;
  }
  const Vertex_matrix& vertex_normals() const {
    if (!normals_) normals_ = Surface_mesh_flows::vertex_normals(X_, F_);
    return *normals_;
  }
  const Vector& angle_defect() const {
    if (!defect_) defect_ = Surface_mesh_flows::angle_defect(X_, F_, is_boundary_);
    return *defect_;
  }
  Vector gaussian_curvature() const { return angle_defect().cwiseQuotient(mass()); }
  const Vertex_matrix& mean_curvature_normal() const {
    if (!mean_curvature_normal_) {
      Vertex_matrix LX = cotangent_laplacian() * X_;
      mean_curvature_normal_ = mass().cwiseInverse().asDiagonal() * LX;
    }
    return *mean_curvature_normal_;
  }
  double area() const { return mass().sum(); }
  /// Signed enclosed volume (1/6) sum_f x_a . (x_b x x_c); positive for outward orientation.
  double volume() const {
    double v = 0;
    for (Index f = 0; f < F_.rows(); ++f)
      v += X_.row(F_(f, 0)).dot(X_.row(F_(f, 1)).cross(X_.row(F_(f, 2))));
    return v / 6.0;
  }
  /// Length of the diagonal of the axis-aligned bounding box.
  double bounding_box_diagonal() const {
    return (X_.colwise().maxCoeff() - X_.colwise().minCoeff()).norm();
  }
  /// Mass-weighted centroid c = (1/A) sum_i M_ii x_i.
  Eigen::RowVector3d centroid() const { return (mass().transpose() * X_) / area(); }

  /// Neighbours of each vertex (sorted by index; not the cyclic order).
  const std::vector<std::vector<int>>& one_rings() const { return rings_; }
  /// Undirected edges (i < j), each once.
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }
  const std::vector<bool>& is_boundary_vertex() const { return is_boundary_; }
  bool is_closed() const { return !has_boundary_; }

private:
  void invalidate() {
    mass_.reset();
    laplacian_current_ = false;
    normals_.reset();
    defect_.reset();
    mean_curvature_normal_.reset();
  }

  void build_connectivity() {
    std::map<std::pair<int, int>, int> edge_faces;
    for (Index f = 0; f < F_.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        int i = F_(f, c), j = F_(f, (c + 1) % 3);
        if (i == j) throw Invalid_input("face " + std::to_string(f) + " repeats a vertex");
        ++edge_faces[std::minmax(i, j)];
      }
    rings_.assign(static_cast<std::size_t>(X_.rows()), {});
    is_boundary_.assign(static_cast<std::size_t>(X_.rows()), false);
    edges_.reserve(edge_faces.size());
    for (const auto& [edge, count] : edge_faces) {
      if (count > 2)
        throw Invalid_input("edge (" + std::to_string(edge.first) + ", " +
                            std::to_string(edge.second) + ") is non-manifold");
      edges_.push_back(edge);
      rings_[edge.first].push_back(edge.second);
      rings_[edge.second].push_back(edge.first);
      if (count == 1) {
        is_boundary_[edge.first] = is_boundary_[edge.second] = true;
        has_boundary_ = true;
      }
    }
    for (auto& ring : rings_) std::sort(ring.begin(), ring.end());
  }

  Vertex_matrix X_;
  Face_matrix F_;
  Mass_kind mass_kind_;
  std::vector<std::vector<int>> rings_;
  std::vector<std::pair<int, int>> edges_;
  std::vector<bool> is_boundary_;
  bool has_boundary_ = false;

  mutable std::optional<Vector> mass_;
  mutable Sparse_matrix laplacian_;
  mutable bool laplacian_current_ = false;
  mutable std::optional<internal::Cotangent_laplacian_slots> laplacian_slots_;
  mutable std::optional<Vertex_matrix> normals_;
  mutable std::optional<Vector> defect_;
  mutable std::optional<Vertex_matrix> mean_curvature_normal_;
};

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
