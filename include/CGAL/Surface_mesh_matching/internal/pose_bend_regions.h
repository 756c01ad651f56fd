// SPDX-License-Identifier: LGPL-3.0-or-later
// The vertex sets of joint bends (handle, free band, fixed rest) on an index-based copy of a
// mesh, the default bend axes and the nesting rule between bends. Used by pose_pair.h.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_POSE_BEND_REGIONS_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_POSE_BEND_REGIONS_H

#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <boost/graph/graph_traits.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

using Invalid_input = CGAL::Surface_mesh_flows::Invalid_input;

/// Vertex positions and edges of a triangle mesh, vertices numbered by the mesh's (initialized)
/// vertex index map, with the descriptors to map back.
template <class TriangleMesh>
struct Pose_mesh_view {
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  std::vector<vertex_descriptor> descriptors;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::pair<std::size_t, std::size_t>> edge_ends;
  double diagonal = 0;  ///< bounding-box diagonal
  Eigen::Vector3d lower, upper;  ///< bounding-box corners

  /// Reads `mesh`; throws Invalid_input when it is empty, not triangulated or has a
  /// non-finite coordinate.
  explicit Pose_mesh_view(const TriangleMesh& mesh) {
    if (num_vertices(mesh) == 0 || num_faces(mesh) == 0)
      throw Invalid_input("the mesh is empty");
    if (!CGAL::is_triangle_mesh(mesh))
      throw Invalid_input("only triangle meshes are supported (the mesh has a non-triangle face)");
    const auto index = CGAL::get_initialized_vertex_index_map(mesh);
    const auto vpm = get(CGAL::vertex_point, mesh);
    descriptors.resize(num_vertices(mesh));
    points.resize(num_vertices(mesh));
    for (auto v : vertices(mesh)) {
      const std::size_t i = get(index, v);
      if (i >= points.size())
        throw Invalid_input("the vertex indices are not 0 to n-1 (a Surface_mesh with removed "
                            "elements: call collect_garbage() first)");
      const auto& p = get(vpm, v);
      points[i] = Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                                  CGAL::to_double(p.z()));
      if (!points[i].allFinite())
        throw Invalid_input("vertex " + std::to_string(i) + " has a non-finite coordinate");
      descriptors[i] = v;
    }
    for (auto e : edges(mesh))
      edge_ends.emplace_back(get(index, source(e, mesh)), get(index, target(e, mesh)));
    const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(mesh);
    lower = Eigen::Vector3d(box.xmin(), box.ymin(), box.zmin());
    upper = Eigen::Vector3d(box.xmax(), box.ymax(), box.zmax());
    diagonal = (upper - lower).norm();
    if (!(diagonal > 0)) throw Invalid_input("the mesh's bounding box is a single point");
  }
};

/// What one bend does to a vertex.
enum class Bend_role : unsigned char { fixed, band, handle };

/// The vertex sets of one bend, in the rest pose (see bend_region()).
struct Bend_region {
  std::vector<Bend_role> role;       ///< per vertex
  std::vector<bool> handle_side;     ///< per vertex: in the region and on the normal's side
  std::vector<std::size_t> handle;   ///< control vertices, rotated rigidly
  std::vector<std::size_t> band;     ///< free vertices
  std::size_t handle_side_size = 0;
  Eigen::Vector3d point, normal, axis;  ///< unit normal and axis
  double degrees = 0;

  bool in_region(std::size_t v) const { return role[v] != Bend_role::fixed; }
};

inline std::string bend_name(std::size_t k) { return "bend " + std::to_string(k + 1); }

/// The region of one bend with plane point `p`, normal `n` (any length), angle `degrees` and an
/// optional axis, for a band of absolute width `band_width`: with s(x) = (x - p).n/|n|, the
/// region is the connected component of {s > -band_width/2} (along mesh edges) that holds the
/// vertex of the band {|s| < band_width/2} nearest to p. Its part with s >= band_width/2 is
/// the handle, the rest of it the band; every vertex outside the region is fixed. Restricting
/// to one component lets a plane across one finger bend that finger only.
/// The default axis is the direction of largest extent of the band (the principal direction of
/// the covariance of the band vertices projected onto the plane): across a flattened limb such
/// as a finger, the direction a joint hinges about. An axis parallel to `n` is rejected.
template <class TriangleMesh>
Bend_region bend_region(const Pose_mesh_view<TriangleMesh>& mesh,
                        const std::vector<std::vector<std::size_t>>& neighbours, std::size_t k,
                        const Eigen::Vector3d& p, const Eigen::Vector3d& n, double degrees,
                        const std::optional<Eigen::Vector3d>& axis, double band_width) {
  const std::string name = bend_name(k);
  if (!p.allFinite() || !n.allFinite() || !std::isfinite(degrees) ||
      (axis && !axis->allFinite()))
    throw Invalid_input(name + ": non-finite point, normal, angle or axis");
  if (!(n.norm() > 0)) throw Invalid_input(name + ": the plane normal is zero");
  const double slack = 1e-9 * mesh.diagonal;
  if ((p.array() < mesh.lower.array() - slack).any() || (p.array() > mesh.upper.array() + slack).any())
    throw Invalid_input(name + ": the bend point lies outside the mesh's bounding box");
  if (!(band_width > 0) || !std::isfinite(band_width))
    throw Invalid_input("the band width must be positive and finite");

  Bend_region r;
  r.point = p;
  r.normal = n.normalized();
  r.degrees = degrees;
  const std::size_t count = mesh.points.size();
  const double half = band_width / 2;
  std::vector<double> s(count);
  std::size_t seed = count;
  double seed_distance = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < count; ++v) {
    s[v] = (mesh.points[v] - p).dot(r.normal);
    const double d = (mesh.points[v] - p).squaredNorm();
    if (std::abs(s[v]) < half && d < seed_distance) {
      seed = v;
      seed_distance = d;
    }
  }
  if (seed == count)
    throw Invalid_input(name + ": no vertex lies in the band around the plane (widen the band)");

  r.role.assign(count, Bend_role::fixed);
  std::vector<std::size_t> stack{seed};
  r.role[seed] = Bend_role::band;
  while (!stack.empty()) {
    const std::size_t v = stack.back();
    stack.pop_back();
    for (std::size_t w : neighbours[v])
      if (r.role[w] == Bend_role::fixed && s[w] > -half) {
        r.role[w] = Bend_role::band;
        stack.push_back(w);
      }
  }
  r.handle_side.assign(count, false);
  for (std::size_t v = 0; v < count; ++v) {
    if (!r.in_region(v)) continue;
    if (s[v] >= half) {
      r.role[v] = Bend_role::handle;
      r.handle.push_back(v);
    } else {
      r.band.push_back(v);
    }
    if (s[v] >= 0) {
      r.handle_side[v] = true;
      ++r.handle_side_size;
    }
  }
  if (r.handle.empty())
    throw Invalid_input(name + ": empty handle (no vertex of the part beyond the band on the "
                        "normal's side)");
  if (r.handle.size() + r.band.size() == count)
    throw Invalid_input(name + ": nothing stays fixed (the plane does not cut the mesh in two)");
  for (const auto& [a, b] : mesh.edge_ends)
    if ((r.role[a] == Bend_role::handle && r.role[b] == Bend_role::fixed) ||
        (r.role[b] == Bend_role::handle && r.role[a] == Bend_role::fixed))
      throw Invalid_input(name + ": an edge spans the whole band (widen the band)");

  if (axis) {
    if (!(axis->norm() > 0) || axis->normalized().cross(r.normal).norm() < 1e-6)
      throw Invalid_input(name + ": the axis is zero or parallel to the plane normal");
    r.axis = axis->normalized();
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t v : r.band) mean += mesh.points[v];
    mean /= double(r.band.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t v : r.band) {
      Eigen::Vector3d d = mesh.points[v] - mean;
      d -= d.dot(r.normal) * r.normal;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    r.axis = eigen.eigenvalues()(2) > 0 ? Eigen::Vector3d(eigen.eigenvectors().col(2))
                                        : Eigen::Vector3d(r.normal.unitOrthogonal());
    r.axis = (r.axis - r.axis.dot(r.normal) * r.normal).normalized();
  }
  return r;
}

/// Whether every region vertex of `inner` is a handle vertex of `outer`.
inline bool nested_in_handle(const Bend_region& inner, const Bend_region& outer) {
  for (std::size_t v = 0; v < inner.role.size(); ++v)
    if (inner.in_region(v) && outer.role[v] != Bend_role::handle) return false;
  return true;
}

/// The regions of all bends; throws Invalid_input unless every two regions are disjoint or one
/// lies inside the other's handle (bends form chains, like the joints of a finger).
template <class TriangleMesh, class Bend>
std::vector<Bend_region> bend_regions(const Pose_mesh_view<TriangleMesh>& mesh,
                                      const std::vector<Bend>& bends, double band_width) {
  if (bends.empty()) throw Invalid_input("no bend given");
  std::vector<std::vector<std::size_t>> neighbours(mesh.points.size());
  for (const auto& [a, b] : mesh.edge_ends) {
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  std::vector<Bend_region> regions;
  for (std::size_t k = 0; k < bends.size(); ++k)
    regions.push_back(bend_region(mesh, neighbours, k, bends[k].point, bends[k].normal,
                                  bends[k].degrees, bends[k].axis, band_width));
  for (std::size_t j = 0; j < regions.size(); ++j)
    for (std::size_t k = j + 1; k < regions.size(); ++k) {
      bool overlap = false;
      for (std::size_t v = 0; v < mesh.points.size() && !overlap; ++v)
        overlap = regions[j].in_region(v) && regions[k].in_region(v);
      if (overlap && !nested_in_handle(regions[j], regions[k]) &&
          !nested_in_handle(regions[k], regions[j]))
        throw Invalid_input(bend_name(j) + " and " + bend_name(k) +
                            " overlap without nesting (the band of one cuts the other's band "
                            "or handle; move the planes apart or narrow the band)");
    }
  return regions;
}

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
