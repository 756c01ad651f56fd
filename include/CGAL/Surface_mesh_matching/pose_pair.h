// SPDX-License-Identifier: LGPL-3.0-or-later
// Pose pairs with known correspondence, for testing and benchmarking shape matching: a mesh is
// bent at joints with CGAL's as-rigid-as-possible deformation (the ground truth, same
// connectivity as the input), then optionally resampled, cropped and reordered (the target).
#ifndef CGAL_SURFACE_MESH_MATCHING_POSE_PAIR_H
#define CGAL_SURFACE_MESH_MATCHING_POSE_PAIR_H

#include <CGAL/Surface_mesh_matching/internal/pose_bend_regions.h>
#include <CGAL/Surface_mesh_flows/Flow_types.h>

#include <CGAL/boost/graph/Face_filtered_graph.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh_deformation.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {

/// Thrown on invalid input; the message names the problem (shared with Surface_mesh_flows).
using Invalid_input = CGAL::Surface_mesh_flows::Invalid_input;

/// One joint bend, in the coordinates of the input (rest) pose.
/// With s(x) = (x - point).normal / |normal|, the part of the mesh on the normal's side of the
/// plane is split into a free band |s| < w/2 (w = the band width) and the handle s >= w/2; only
/// the connected part of {s > -w/2} that holds the band vertex nearest to `point` counts, so a
/// plane across the base of one finger moves that finger only. The handle is rotated rigidly by
/// `degrees` (right-handed) about the axis through `point`, the band follows as rigidly as
/// possible, everything else stays fixed.
struct Joint_bend {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< on the plane, inside the limb
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX(); ///< from the fixed rest towards the handle
  double degrees = 0;                                ///< rotation angle about the axis
  /// Rotation axis (any length, not parallel to the normal). Default: the direction of largest
  /// extent of the band's cross-section (principal direction of the band vertices projected
  /// onto the plane), which is the hinge direction of a flattened limb such as a finger.
  std::optional<Eigen::Vector3d> axis;
};

/// A region removed from the target to make a partial scan: a ball or a half-space.
struct Crop_region {
  enum class Shape { none, ball, half_space };
  Shape shape = Shape::none;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< ball centre, or a point on the plane
  double radius = 0;                                 ///< ball radius (absolute)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< half-space {(x - center).normal > 0}

  static Crop_region ball(const Eigen::Vector3d& c, double r) {
    Crop_region region;
    region.shape = Shape::ball;
    region.center = c;
    region.radius = r;
    return region;
  }
  static Crop_region half_space(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    Crop_region region;
    region.shape = Shape::half_space;
    region.center = p;
    region.normal = n;
    return region;
  }
  /// Whether `x` lies in the region (closed ball, open half-space).
  bool contains(const Eigen::Vector3d& x) const {
    switch (shape) {
      case Shape::ball: return (x - center).squaredNorm() <= radius * radius;
      case Shape::half_space: return (x - center).dot(normal) > 0;
      case Shape::none: break;
    }
    return false;
  }
};

/// Options of make_pose_pair() and of the functions it calls.
struct Pose_pair_options {
  /// Width of the free band around each bend plane, relative to the bounding-box diagonal of
  /// the input. A bend of angle a on a limb of radius r needs a band of about a*r to stay
  /// smooth.
  double band_width = 0.05;
  /// Maximum number of ARAP iterations (local rotation fit + global solve) per bend.
  unsigned int arap_iterations = 50;
  /// ARAP stops earlier when the relative energy change of an iteration falls below this.
  double arap_tolerance = 1e-6;
  /// Target edge length of the isotropic remeshing of the target, relative to the bounding-box
  /// diagonal of the input; 0 = no remeshing (the target keeps the input's sampling).
  double remesh_edge_length = 0;
  /// Iterations of isotropic remeshing (split, collapse, flip, relax and project).
  unsigned int remesh_iterations = 3;
  /// Removed from the target after remeshing; Shape::none = nothing removed.
  Crop_region crop;
  /// Seed of the random order of the target's vertices and faces, so that vertex indices
  /// carry no correspondence; 0 keeps the order.
  unsigned int seed = 1;
};

/// The result of make_pose_pair().
template <class TriangleMesh>
struct Pose_pair {
  TriangleMesh ground_truth;      ///< the input's connectivity and vertex order in the new pose
  TriangleMesh target;            ///< the new pose, resampled, cropped and reordered
  std::vector<int> labels;        ///< per input vertex, see part_labels()
  std::vector<Joint_bend> bends;  ///< the bends as used, see resolve_bends()
};

namespace internal {

/// What the bends determine on the rest pose, computed once: the regions, and from them the
/// resolved bends, the labels and the bent mesh.
template <class TriangleMesh>
struct Bend_setup {
  Pose_mesh_view<TriangleMesh> view;
  std::vector<Bend_region> regions;

  Bend_setup(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
             const Pose_pair_options& options)
      : view(mesh), regions(bend_regions(view, bends, options.band_width * view.diagonal)) {}

  std::vector<Joint_bend> resolved(const std::vector<Joint_bend>& bends) const {
    std::vector<Joint_bend> result = bends;
    for (std::size_t k = 0; k < bends.size(); ++k) {
      result[k].normal = regions[k].normal;
      result[k].axis = regions[k].axis;
    }
    return result;
  }

  std::vector<int> labels() const {
    const std::size_t count = view.points.size();
    std::vector<int> result(count, 0);
    std::vector<std::size_t> size(count, count + 1);  // of the innermost handle side so far
    for (std::size_t k = 0; k < regions.size(); ++k)
      for (std::size_t v = 0; v < count; ++v)
        if (regions[k].handle_side[v] && regions[k].handle_side_size < size[v]) {
          result[v] = int(k) + 1;
          size[v] = regions[k].handle_side_size;
        }
    return result;
  }

  /// `visitor(k)` is called before bend k.
  template <class Visitor>
  TriangleMesh bent(const TriangleMesh& mesh, const Pose_pair_options& options,
                    Visitor&& visitor) const {
    TriangleMesh posed = mesh;
    const Pose_mesh_view<TriangleMesh> posed_view(posed);  // descriptors of the copy
    std::vector<Eigen::Isometry3d> applied;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      visitor(k);
      const Bend_region& r = regions[k];
      Eigen::Isometry3d carried = Eigen::Isometry3d::Identity();
      for (std::size_t j = 0; j < k; ++j)
        if (nested_in_handle(r, regions[j])) carried = applied[j] * carried;
      const Eigen::Vector3d center = carried * r.point;
      const Eigen::Vector3d axis = carried.linear() * r.axis;
      const Eigen::Quaterniond rotation(Eigen::AngleAxisd(r.degrees * M_PI / 180, axis));
      applied.push_back(Eigen::Translation3d(center) * rotation * Eigen::Translation3d(-center));

      using Deformation =
          CGAL::Surface_mesh_deformation<TriangleMesh, CGAL::Default, CGAL::Default, CGAL::SRE_ARAP>;
      Deformation deformation(posed);
      std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> handle, band;
      for (std::size_t v : r.handle) handle.push_back(posed_view.descriptors[v]);
      for (std::size_t v : r.band) band.push_back(posed_view.descriptors[v]);
      deformation.insert_roi_vertices(band.begin(), band.end());
      deformation.insert_roi_vertices(handle.begin(), handle.end());
      deformation.insert_control_vertices(handle.begin(), handle.end());
      if (!deformation.preprocess())
        throw std::runtime_error(bend_name(k) + ": the ARAP system cannot be factored");
      deformation.rotate(handle.begin(), handle.end(), center, rotation);
      deformation.deform(options.arap_iterations, options.arap_tolerance);
      for (auto v : band) {
        const auto& p = get(CGAL::vertex_point, posed, v);
        if (!std::isfinite(CGAL::to_double(p.x())) || !std::isfinite(CGAL::to_double(p.y())) ||
            !std::isfinite(CGAL::to_double(p.z())))
          throw std::runtime_error(bend_name(k) + ": ARAP produced non-finite positions");
      }
    }
    return posed;
  }
};

}  // namespace internal

/// The bends with their normals and axes as used: unit normal, and the axis filled in (the
/// default of Joint_bend::axis where none was given), in rest-pose coordinates.
/// \tparam TriangleMesh a model of `FaceListGraph` with an internal vertex point map.
/// \throws Invalid_input as bend_mesh().
template <class TriangleMesh>
std::vector<Joint_bend> resolve_bends(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
                                      const Pose_pair_options& options = {}) {
  return internal::Bend_setup<TriangleMesh>(mesh, bends, options).resolved(bends);
}

/// Bends `mesh` at each joint in turn with CGAL::Surface_mesh_deformation (SRE_ARAP: ARAP with
/// smoothed rotations, Sorkine and Alexa 2007; Levi and Gotsman 2014): region of interest =
/// handle + band, control vertices = the handle, set to its rigid rotation; vertices outside
/// the region do not move. Regions are computed on the input pose (see Joint_bend); two
/// regions must be disjoint or one must lie in the other's handle. Bends are applied in the
/// given order, and a bend whose region lies in the handle of an earlier bend moves with it:
/// its point and axis are carried by the earlier rotations (so a chain base-to-tip bends like
/// a finger). Returns the ground truth: `mesh`'s connectivity and vertex order, new positions.
/// Open meshes are accepted (ARAP does not need a closed surface).
/// Complexity: per bend O(V + E) for its region, O(B^2 V) for the nesting check of B bends,
/// one sparse LU factorization of the region's Laplacian and per iteration one solve and one
/// 3x3 polar decomposition per region vertex.
/// \tparam TriangleMesh a model of `FaceListGraph` and `MutableFaceGraph` with an internal
///         vertex point map (Surface_mesh, Polyhedron_3).
/// \throws Invalid_input on an empty, non-triangle or non-finite mesh, no bend, a non-finite
///         bend, a zero normal, a bend point outside the bounding box, an empty band or handle,
///         a plane that leaves nothing fixed, a band narrower than the edges, an axis parallel
///         to the normal or overlapping bends.
/// \throws std::runtime_error when the ARAP system cannot be factored or the result is not finite.
template <class TriangleMesh>
TriangleMesh bend_mesh(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
                       const Pose_pair_options& options = {}) {
  return internal::Bend_setup<TriangleMesh>(mesh, bends, options).bent(mesh, options, [](std::size_t) {});
}

/// Per-vertex part labels implied by the bends, in `mesh`'s vertex order: 0 for the rest, k+1
/// for the vertices on the handle side (s >= 0, see Joint_bend) of bend k. A vertex on the
/// handle sides of nested bends gets the innermost one, so a chain of bends along a limb gives
/// a chain of parts.
/// \throws Invalid_input as bend_mesh().
template <class TriangleMesh>
std::vector<int> part_labels(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
                             const Pose_pair_options& options = {}) {
  return internal::Bend_setup<TriangleMesh>(mesh, bends, options).labels();
}

/// Resamples `mesh` in place with CGAL::Polygon_mesh_processing::isotropic_remeshing to the
/// absolute target `edge_length` (`iterations` rounds of split, collapse, flip, tangential
/// relaxation and projection onto the input), so that the sampling differs from the input's;
/// a closed manifold mesh stays closed and manifold. The result is compact (no removed
/// elements), vertex indices 0 to n-1.
/// \throws Invalid_input on a non-triangle, empty or non-finite mesh, an edge length that is
///         not positive and finite, or one so small that the result would exceed 10^7 faces.
template <class TriangleMesh>
void resample(TriangleMesh& mesh, double edge_length, unsigned int iterations = 3) {
  const internal::Pose_mesh_view<TriangleMesh> checked(mesh);
  if (!(edge_length > 0) || !std::isfinite(edge_length))
    throw Invalid_input("the remeshing edge length must be positive and finite");
  const double area = CGAL::to_double(CGAL::Polygon_mesh_processing::area(mesh));
  const double faces_expected = area / (std::sqrt(3.0) / 4 * edge_length * edge_length);
  if (faces_expected > 1e7)
    throw Invalid_input("the remeshing edge length is too small (about " +
                        std::to_string(std::llround(faces_expected)) + " faces)");
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(mesh), edge_length, mesh, CGAL::parameters::number_of_iterations(iterations));
  TriangleMesh compact;  // without the elements the remeshing removed: indices 0..n-1 again
  CGAL::copy_face_graph(mesh, compact);
  mesh = std::move(compact);
}

/// Removes from `mesh` every face with a vertex in `region`, and the vertices left without a
/// face: a partial scan (the result is open). Vertices made non-manifold by the removal are
/// duplicated (CGAL::Polygon_mesh_processing::duplicate_non_manifold_vertices).
/// \throws Invalid_input on an invalid mesh or region (non-finite, radius <= 0, zero normal,
///         Shape::none), or when the region holds no vertex or every vertex.
template <class TriangleMesh>
void crop(TriangleMesh& mesh, const Crop_region& region) {
  const internal::Pose_mesh_view<TriangleMesh> view(mesh);
  if (region.shape == Crop_region::Shape::none) throw Invalid_input("no crop region given");
  if (!region.center.allFinite() || !std::isfinite(region.radius) || !region.normal.allFinite())
    throw Invalid_input("the crop region is not finite");
  if (region.shape == Crop_region::Shape::ball && !(region.radius > 0))
    throw Invalid_input("the crop ball's radius must be positive");
  if (region.shape == Crop_region::Shape::half_space && !(region.normal.norm() > 0))
    throw Invalid_input("the crop half-space's normal is zero");
  const auto index = CGAL::get_initialized_vertex_index_map(mesh);
  std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> kept;
  bool removes = false;
  for (auto f : faces(mesh)) {
    bool inside = false;
    for (auto v : vertices_around_face(halfedge(f, mesh), mesh))
      inside = inside || region.contains(view.points[get(index, v)]);
    if (inside)
      removes = true;
    else
      kept.push_back(f);
  }
  if (!removes) throw Invalid_input("the crop region holds no vertex of the mesh");
  if (kept.empty()) throw Invalid_input("the crop region holds the whole mesh");
  const CGAL::Face_filtered_graph<TriangleMesh> remaining(mesh, kept);
  TriangleMesh cropped;
  CGAL::copy_face_graph(remaining, cropped);
  CGAL::Polygon_mesh_processing::duplicate_non_manifold_vertices(cropped);
  mesh = std::move(cropped);
}

/// Reorders the vertices and the faces of `mesh` by a random permutation drawn from `seed`
/// (std::mt19937), keeping the geometry, each face's orientation and the combinatorics.
/// \throws Invalid_input on an empty, non-triangle or non-finite mesh.
template <class TriangleMesh>
void shuffle_elements(TriangleMesh& mesh, unsigned int seed) {
  const internal::Pose_mesh_view<TriangleMesh> checked(mesh);
  using Point = typename boost::property_traits<
      typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>::value_type;
  const auto index = CGAL::get_initialized_vertex_index_map(mesh);
  std::mt19937 random(seed);
  std::vector<std::size_t> order(num_vertices(mesh));
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::shuffle(order.begin(), order.end(), random);  // new index of old vertex i = order[i]
  std::vector<Point> points(order.size());
  for (auto v : vertices(mesh)) points[order[get(index, v)]] = get(CGAL::vertex_point, mesh, v);
  std::vector<std::vector<std::size_t>> polygons;
  for (auto f : faces(mesh)) {
    polygons.emplace_back();
    for (auto v : vertices_around_face(halfedge(f, mesh), mesh))
      polygons.back().push_back(order[get(index, v)]);
  }
  std::shuffle(polygons.begin(), polygons.end(), random);
  TriangleMesh shuffled;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, shuffled);
  mesh = std::move(shuffled);
}

/// Makes a pose pair from `mesh`: ground truth = bend_mesh(), labels = part_labels(), bends =
/// resolve_bends(), target = the ground truth resampled (Pose_pair_options::remesh_edge_length),
/// cropped (Pose_pair_options::crop) and reordered (Pose_pair_options::seed), in that order.
/// `visitor(stage, fraction)` is called with the stage name ("bend 1", ..., "remesh", "crop",
/// "reorder", "done") and the fraction of the work done, for progress reporting.
/// \throws Invalid_input and std::runtime_error as the functions it calls.
template <class TriangleMesh, class Visitor>
Pose_pair<TriangleMesh> make_pose_pair(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
                                       const Pose_pair_options& options, Visitor&& visitor) {
  if (!(options.remesh_edge_length >= 0) || !std::isfinite(options.remesh_edge_length))
    throw Invalid_input("the remeshing edge length must be non-negative and finite");
  const internal::Bend_setup<TriangleMesh> setup(mesh, bends, options);
  Pose_pair<TriangleMesh> pair;
  pair.labels = setup.labels();
  pair.bends = setup.resolved(bends);
  pair.ground_truth = setup.bent(mesh, options, [&](std::size_t k) {
    visitor(internal::bend_name(k).c_str(), 0.6 * double(k) / double(bends.size()));
  });
  pair.target = pair.ground_truth;
  if (options.remesh_edge_length > 0) {
    visitor("remesh", 0.6);
    resample(pair.target, options.remesh_edge_length * setup.view.diagonal, options.remesh_iterations);
  }
  if (options.crop.shape != Crop_region::Shape::none) {
    visitor("crop", 0.9);
    crop(pair.target, options.crop);
  }
  if (options.seed != 0) {
    visitor("reorder", 0.95);
    shuffle_elements(pair.target, options.seed);
  }
  visitor("done", 1.0);
  return pair;
}

/// make_pose_pair() without progress reporting.
template <class TriangleMesh>
Pose_pair<TriangleMesh> make_pose_pair(const TriangleMesh& mesh, const std::vector<Joint_bend>& bends,
                                       const Pose_pair_options& options = {}) {
  return make_pose_pair(mesh, bends, options, [](const char*, double) {});
}

}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
