// SPDX-License-Identifier: LGPL-3.0-or-later
// Mesh hierarchy and pyramid coordinates: exact reconstruction, rigid and scale covariance,
// interpolation of smooth deformations, part-boundary importance, valid rings and manifold
// levels on CGAL's sample meshes, and bad input.
#include <CGAL/Surface_mesh_flows/Part_segmentation.h>
#include <CGAL/Surface_mesh_matching/Mesh_hierarchy.h>
#include <CGAL/Surface_mesh_matching/pyramid_coordinates.h>

#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <gtest/gtest.h>

#include "test_fixtures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace SMM = CGAL::Surface_mesh_matching;
namespace SMF = CGAL::Surface_mesh_flows;
using fixtures::Matrices;
using SMF::Face_matrix;
using SMF::Vertex_matrix;
using Row = Eigen::RowVector3d;

// One of CGAL's sample meshes as matrices; false when libcgal-demo is not installed.
bool sample_mesh(const std::string& name, Matrices& m) {
  const std::string path = fixtures::cgal_sample_mesh(name);
  if (path.empty()) return false;
  fixtures::Mesh mesh;
  if (!CGAL::IO::read_polygon_mesh(path, mesh)) return false;
  SMF::extract_mesh_matrices(mesh, m.V, m.F);
  return true;
}

// A ring of k points around the origin at radius ~1 in the plane z = 0, with the given radial
// factors and heights, counter-clockwise seen from +z.
std::vector<Row> planar_ring(const std::vector<double>& radii, const std::vector<double>& heights) {
  std::vector<Row> ring;
  const std::size_t k = radii.size();
  for (std::size_t i = 0; i < k; ++i) {
    const double a = 2 * M_PI * double(i) / double(k);
    ring.emplace_back(radii[i] * std::cos(a), radii[i] * std::sin(a), heights[i]);
  }
  return ring;
}

std::vector<Row> moved(const std::vector<Row>& ring, const Eigen::Matrix3d& R, const Row& t,
                       double s) {
  std::vector<Row> out;
  for (const Row& p : ring) out.push_back(s * p * R.transpose() + t);
  return out;
}

double max_row_distance(const Vertex_matrix& a, const Vertex_matrix& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

double bounding_box_diagonal(const Vertex_matrix& V) {
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

// A smooth deformation of space with displacement amplitude `amplitude` * diagonal.
Vertex_matrix smoothly_deformed(const Vertex_matrix& X, const Row& centre, double diagonal,
                                double amplitude) {
  Vertex_matrix Y = X;
  const double w = 2 * M_PI / diagonal;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Row p = X.row(i) - centre;
    Y.row(i) += amplitude * diagonal *
                Row(std::sin(w * p.y()), std::cos(w * p.z()) - 1, std::sin(w * p.x() + 0.3));
  }
  return Y;
}

// Whether faces F over n vertices form a manifold mesh (every edge in at most two faces, with
// opposite orientations, every vertex a single fan), closed when `closed`, with Euler
// characteristic chi.
::testing::AssertionResult is_manifold_mesh(const Face_matrix& F, Eigen::Index n, bool closed,
                                            int chi) {
  Matrices m;
  m.V = Vertex_matrix::Zero(n, 3);
  m.F = F;
  std::vector<std::vector<std::size_t>> polygons;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    polygons.push_back({std::size_t(F(f, 0)), std::size_t(F(f, 1)), std::size_t(F(f, 2))});
  if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons))
    return ::testing::AssertionFailure() << "the faces do not form a manifold oriented mesh";
  const fixtures::Mesh mesh = fixtures::to_mesh(m);
  std::vector<fixtures::Mesh::Halfedge_index> pinched;
  CGAL::Polygon_mesh_processing::non_manifold_vertices(mesh, std::back_inserter(pinched));
  if (!pinched.empty())
    return ::testing::AssertionFailure() << pinched.size() << " non-manifold vertices";
  if (closed && !CGAL::is_closed(mesh)) return ::testing::AssertionFailure() << "the mesh is open";
  const int euler =
      int(mesh.number_of_vertices()) - int(mesh.number_of_edges()) + int(mesh.number_of_faces());
  if (euler != chi)
    return ::testing::AssertionFailure()
           << "Euler characteristic " << euler << " instead of " << chi;
  return ::testing::AssertionSuccess();
}

int euler_characteristic(const Matrices& m) {
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) edges.insert(std::minmax(m.F(f, c), m.F(f, (c + 1) % 3)));
  return int(m.V.rows()) - int(edges.size()) + int(m.F.rows());
}

// ---------------------------------------------------------------------------------------------
// Pyramid coordinates of one ring

TEST(PyramidCoordinates, ReconstructTheVertexFromItsRing) {
  const std::vector<Row> ring =
      planar_ring({1, 1.2, 0.9, 1.1, 1.0, 0.8, 1.05}, {0.1, -0.2, 0.05, 0.3, -0.1, 0.0, 0.2});
  const Row v(0.12, -0.07, 0.4);
  const auto c = SMM::compute_pyramid_coordinates(v, ring);
  ASSERT_TRUE(c);
  ASSERT_EQ(c->weights.size(), ring.size());
  EXPECT_NEAR(std::accumulate(c->weights.begin(), c->weights.end(), 0.0), 1.0, 1e-14);
  for (double w : c->weights) EXPECT_GT(w, 0);  // a convex ring: every vertex has a weight
  EXPECT_LT((SMM::reconstruct_from_pyramid_coordinates(ring, *c) - v).norm(), 1e-14);
}

TEST(PyramidCoordinates, ConcaveRingVertexGetsWeightZero) {
  // Vertex 2 is pulled in so far that it is reflex; the ring stays star-shaped around v.
  const std::vector<Row> ring = planar_ring({1, 1, 0.3, 1, 1, 1}, {0, 0.1, 0, -0.1, 0, 0.05});
  const Row v(-0.05, 0.02, 0.25);
  const auto c = SMM::compute_pyramid_coordinates(v, ring);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->weights[2], 0.0);
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (i != 2) EXPECT_GT(c->weights[i], 0) << "ring vertex " << i;
  EXPECT_NEAR(std::accumulate(c->weights.begin(), c->weights.end(), 0.0), 1.0, 1e-14);
  EXPECT_LT((SMM::reconstruct_from_pyramid_coordinates(ring, *c) - v).norm(), 1e-14);
}

TEST(PyramidCoordinates, RefuseRingsThatAreNotStarShaped) {
  const std::vector<Row> ring = planar_ring({1, 1, 1, 1, 1, 1}, {0, 0, 0, 0, 0, 0});
  // v projects outside the ring.
  EXPECT_FALSE(SMM::compute_pyramid_coordinates(Row(1.5, 0, 0.1), ring));
  EXPECT_FALSE(SMM::is_projected_ring_star_shaped(Row(1.5, 0, 0.1), ring));
  // v projects inside the polygon but outside its kernel (a deep notch hides part of it).
  const std::vector<Row> notched = planar_ring({1, 1, 0.1, 1, 1, 1}, {0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(SMM::compute_pyramid_coordinates(Row(0.55, 0.55, 0.1), notched));
  // A ring whose projection is degenerate: all points on a line.
  const std::vector<Row> line = {Row(0, 0, 0), Row(1, 0, 0), Row(2, 0, 0), Row(3, 0, 0)};
  EXPECT_FALSE(SMM::compute_pyramid_coordinates(Row(1.5, 0, 1), line));
  // Fewer than three ring vertices.
  EXPECT_FALSE(SMM::compute_pyramid_coordinates(Row(0, 0, 1), {Row(1, 0, 0), Row(0, 1, 0)}));
  EXPECT_FALSE(SMM::is_projected_ring_star_shaped(Row(0, 0, 1), {}));
}

TEST(PyramidCoordinates, FollowRigidMotionsAndScalingsOfTheRing) {
  const std::vector<Row> ring =
      planar_ring({1, 1.2, 0.4, 1.1, 1.0, 0.8}, {0.1, -0.2, 0.05, 0.3, -0.1, 0.0});
  const Row v(0.1, 0.05, -0.3);
  const auto c = SMM::compute_pyramid_coordinates(v, ring);
  ASSERT_TRUE(c);
  const Eigen::Matrix3d R = fixtures::rotation(73, Eigen::Vector3d(1, -2, 0.5));
  const Row t(3, -1, 7);
  for (double s : {1.0, 1e-3, 2.5, 1e3}) {
    const Row expected = s * v * R.transpose() + t;
    EXPECT_LT(
        (SMM::reconstruct_from_pyramid_coordinates(moved(ring, R, t, s), *c) - expected).norm(),
        1e-12 * std::max(1.0, s))
        << "scale " << s;
  }
}

TEST(PyramidCoordinates, ReconstructionRefusesARingOfAnotherSize) {
  const std::vector<Row> ring = planar_ring({1, 1, 1, 1, 1}, {0, 0, 0, 0, 0});
  const auto c = SMM::compute_pyramid_coordinates(Row(0.1, 0.1, 0.5), ring);
  ASSERT_TRUE(c);
  try {
    SMM::reconstruct_from_pyramid_coordinates(std::vector<Row>(ring.begin(), ring.end() - 1), *c);
    ADD_FAILURE() << "no exception";
  } catch (const SMF::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("5 weights for a ring of 4"), std::string::npos)
        << e.what();
  }
}

TEST(PyramidCoordinates, DegenerateMovedRingGivesAFinitePosition) {
  const std::vector<Row> ring = planar_ring({1, 1, 1, 1, 1}, {0, 0, 0, 0, 0});
  const auto c = SMM::compute_pyramid_coordinates(Row(0.1, 0.1, 0.5), ring);
  ASSERT_TRUE(c);
  const std::vector<Row> collapsed(ring.size(), Row(2, 3, 4));
  const Row v = SMM::reconstruct_from_pyramid_coordinates(collapsed, *c);
  EXPECT_TRUE(v.allFinite());
  EXPECT_LT((v - Row(2, 3, 4)).norm(), 1e-14);
}

// ---------------------------------------------------------------------------------------------
// The hierarchy: structure

TEST(MeshHierarchy, LevelsAreNestedSubsetsOfTheRequestedSizes) {
  const Matrices m = fixtures::icosphere(4);  // 2562 vertices
  SMM::Hierarchy_options options;
  options.coarse_levels = 2;
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  ASSERT_EQ(h.number_of_levels(), 3u);
  EXPECT_EQ(h.number_of_vertices(0), std::size_t(m.V.rows()));
  EXPECT_EQ(h.number_of_vertices(1), std::size_t(std::lround(0.1 * double(m.V.rows()))));
  EXPECT_EQ(h.number_of_vertices(2),
            std::size_t(std::lround(0.1 * double(h.number_of_vertices(1)))));
  for (std::size_t k = 1; k < h.number_of_levels(); ++k) {
    const std::vector<int>& coarse = h.vertex_indices(k);
    const std::vector<int>& fine = h.vertex_indices(k - 1);
    EXPECT_TRUE(std::is_sorted(coarse.begin(), coarse.end()));
    // Each coarse vertex is a fine vertex; the finer-level indices point at it.
    for (std::size_t j = 0; j < coarse.size(); ++j) {
      EXPECT_EQ(fine[std::size_t(h.indices_in_finer_level(k)[j])], coarse[j]);
      EXPECT_EQ(h.index_in_level(k, coarse[j]), int(j));
    }
    // Removed vertices are exactly the fine ones missing from the coarse level.
    std::vector<int> removed;
    for (const SMM::Removed_vertex& r : h.removed_vertices(k)) {
      removed.push_back(r.vertex);
      EXPECT_EQ(h.index_in_level(k, r.vertex), -1);
      for (int u : r.ring)
        EXPECT_GE(h.index_in_level(k - 1, u), 0) << "ring vertex not in level " << k - 1;
    }
    EXPECT_EQ(removed.size() + coarse.size(), fine.size());
    std::vector<int> all = coarse;
    all.insert(all.end(), removed.begin(), removed.end());
    std::sort(all.begin(), all.end());
    EXPECT_EQ(all, fine);
    // Positions of a level are the input positions of its vertices.
    const Vertex_matrix X = h.positions(k);
    for (std::size_t j = 0; j < coarse.size(); ++j)
      EXPECT_EQ(Row(X.row(Eigen::Index(j))), Row(m.V.row(coarse[j])));
    EXPECT_TRUE(is_manifold_mesh(h.faces(k), Eigen::Index(coarse.size()), true, 2));
  }
}

TEST(MeshHierarchy, AutomaticLevelsKeepAtLeastTheMinimumSize) {
  const Matrices m = fixtures::icosphere(5);  // 10242 vertices
  SMM::Hierarchy_options options;
  options.minimum_coarse_vertices = 100;
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  ASSERT_EQ(h.number_of_levels(), 3u);  // 10242 -> 1024 -> 102; 10 would be below 100
  EXPECT_GE(h.number_of_vertices(h.coarsest_level()), 100u);
  EXPECT_LT(std::lround(0.1 * double(h.number_of_vertices(h.coarsest_level()))), 100);
  // A mesh smaller than 10 times the minimum gets no coarse level.
  const Matrices small = fixtures::icosphere(2);  // 162 vertices
  EXPECT_EQ(SMM::build_mesh_hierarchy(small.V, small.F, options).number_of_levels(), 1u);
}

TEST(MeshHierarchy, ExplicitLevelSizesAreMet) {
  const Matrices m = fixtures::icosphere(4);
  SMM::Hierarchy_options options;
  options.level_sizes = {1500, 400, 37};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  ASSERT_EQ(h.number_of_levels(), 4u);
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_EQ(h.number_of_vertices(k), std::size_t(options.level_sizes[k - 1]));
    EXPECT_TRUE(is_manifold_mesh(h.faces(k), Eigen::Index(h.number_of_vertices(k)), true, 2));
  }
}

TEST(MeshHierarchy, RingsAreCounterClockwiseSeenFromOutside) {
  // On a sphere every vertex lies outside the plane of its ring: with the rings ordered
  // counter-clockwise seen from outside, the fan normal points out and every offset is > 0.
  const Matrices m = fixtures::icosphere(4);
  SMM::Hierarchy_options options;
  options.level_sizes = {100};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  ASSERT_FALSE(h.removed_vertices(1).empty());
  for (const SMM::Removed_vertex& r : h.removed_vertices(1))
    EXPECT_GT(r.coordinates.normal_offset, 0) << r.vertex;
}

TEST(MeshHierarchy, ProtectedVerticesAreInEveryLevel) {
  const Matrices m = fixtures::icosphere(4);
  SMM::Hierarchy_options options;
  options.level_sizes = {300, 40};
  options.protected_vertices = {5, 17, 100, 999, 2000, 2561};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  for (std::size_t k = 0; k < h.number_of_levels(); ++k)
    for (int v : options.protected_vertices) EXPECT_GE(h.index_in_level(k, v), 0) << "level " << k;
}

TEST(MeshHierarchy, LabelsAndPerVertexDataAreRestrictedToEachLevel) {
  const Matrices m = fixtures::icosphere(3);
  std::vector<int> labels(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) labels[std::size_t(i)] = m.V(i, 2) > 0.2 ? 7 : 3;
  SMM::Hierarchy_options options;
  options.level_sizes = {200, 50};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options, labels);
  for (std::size_t k = 0; k < h.number_of_levels(); ++k) {
    const std::vector<int> level_labels = h.labels(k);
    ASSERT_EQ(level_labels.size(), h.number_of_vertices(k));
    for (std::size_t j = 0; j < level_labels.size(); ++j)
      EXPECT_EQ(level_labels[j], labels[std::size_t(h.vertex_indices(k)[j])]);
    EXPECT_EQ(h.restrict_to_level(k, labels), level_labels);
  }
  EXPECT_TRUE(SMM::build_mesh_hierarchy(m.V, m.F, options).labels(1).empty());
}

TEST(MeshHierarchy, SurfaceMeshAndPolyhedronGiveTheSameHierarchyAsMatrices) {
  const Matrices m = fixtures::deformed_icosphere(3, Row(1, 0.7, 1.3), 0.01, 4, Row(0.5, 0, 0));
  SMM::Hierarchy_options options;
  options.level_sizes = {120, 30};
  const SMM::Mesh_hierarchy from_matrices = SMM::build_mesh_hierarchy(m.V, m.F, options);
  const SMM::Mesh_hierarchy from_surface_mesh =
      SMM::build_mesh_hierarchy(fixtures::to_mesh(m), options);
  const SMM::Mesh_hierarchy from_polyhedron =
      SMM::build_mesh_hierarchy(fixtures::to_mesh<fixtures::Polyhedron>(m), options);
  for (const SMM::Mesh_hierarchy* h : {&from_surface_mesh, &from_polyhedron}) {
    ASSERT_EQ(h->number_of_levels(), from_matrices.number_of_levels());
    for (std::size_t k = 1; k < h->number_of_levels(); ++k) {
      EXPECT_EQ(h->vertex_indices(k), from_matrices.vertex_indices(k));
      EXPECT_EQ(h->faces(k), from_matrices.faces(k));
    }
  }
}

TEST(MeshHierarchy, ConcurrentBuildsGiveTheSameHierarchies) {
  // Template and target hierarchies can be built on two threads: no shared state.
  const Matrices a = fixtures::deformed_icosphere(4, Row(1, 0.7, 1.3), 0.01, 5, Row(0, 0, 0));
  const Matrices b = fixtures::deformed_icosphere(4, Row(1.2, 1, 0.8), 0.01, 6, Row(1, 0, 0));
  SMM::Hierarchy_options options;
  options.level_sizes = {500, 60};
  std::optional<SMM::Mesh_hierarchy> from_thread;
  std::thread worker([&] { from_thread.emplace(SMM::build_mesh_hierarchy(b.V, b.F, options)); });
  const SMM::Mesh_hierarchy here = SMM::build_mesh_hierarchy(a.V, a.F, options);
  worker.join();
  ASSERT_TRUE(from_thread);
  for (const auto& [h, m] :
       {std::pair<const SMM::Mesh_hierarchy*, const Matrices*>(&here, &a),
        std::pair<const SMM::Mesh_hierarchy*, const Matrices*>(&*from_thread, &b)}) {
    const SMM::Mesh_hierarchy sequential = SMM::build_mesh_hierarchy(m->V, m->F, options);
    for (std::size_t k = 1; k < sequential.number_of_levels(); ++k) {
      EXPECT_EQ(h->vertex_indices(k), sequential.vertex_indices(k));
      EXPECT_EQ(h->faces(k), sequential.faces(k));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Reconstruction

// The hierarchies the reconstruction tests run on: an irregular synthetic mesh and, when
// installed, CGAL's elephant and camel.
std::vector<std::pair<std::string, Matrices>> reconstruction_meshes() {
  std::vector<std::pair<std::string, Matrices>> meshes;
  meshes.emplace_back("deformed icosphere",
                      fixtures::deformed_icosphere(4, Row(1, 0.6, 1.4), 0.01, 11, Row(2, -1, 0.5)));
  for (const char* name : {"elephant.off", "camel.off"}) {
    Matrices s;
    if (sample_mesh(name, s)) meshes.emplace_back(name, s);
  }
  return meshes;
}

// Two coarse levels of 20% and 4% of the input.
SMM::Hierarchy_options two_levels(const Matrices& m) {
  SMM::Hierarchy_options options;
  options.level_sizes = {int(m.V.rows() / 5), int(m.V.rows() / 25)};
  return options;
}

TEST(MeshHierarchy, UndeformedCoarseLevelsReconstructTheInput) {
  for (const auto& [name, m] : reconstruction_meshes()) {
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m));
    for (std::size_t k = 1; k < h.number_of_levels(); ++k) {
      EXPECT_LT(fixtures::relative_error(h.refine(k, h.positions(k)), h.positions(k - 1)), 1e-9)
          << name << " level " << k;
      EXPECT_LT(fixtures::relative_error(h.refine_to_finest(k, h.positions(k)), m.V), 1e-9)
          << name << " level " << k;
    }
  }
}

TEST(MeshHierarchy, RigidMotionOfTheCoarseMeshMovesTheFineMeshTheSameWay) {
  for (const auto& [name, m] : reconstruction_meshes()) {
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m));
    const std::size_t top = h.coarsest_level();
    const Eigen::Matrix3d R = fixtures::rotation(131, Eigen::Vector3d(0.3, 1, -0.7));
    const Row t(10, -4, 2.5);
    const Vertex_matrix fine =
        h.refine_to_finest(top, fixtures::rigidly_moved(h.positions(top), R, t));
    EXPECT_LT(fixtures::relative_error(fine, fixtures::rigidly_moved(m.V, R, t)), 1e-9) << name;
  }
}

TEST(MeshHierarchy, UniformScalingOfTheCoarseMeshScalesTheFineMesh) {
  for (const auto& [name, m] : reconstruction_meshes()) {
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m));
    const std::size_t top = h.coarsest_level();
    const Row centre(0.3, -2, 1);
    for (double s : {1e-3, 3.0, 1e4}) {
      const Vertex_matrix scaled_coarse =
          (s * (h.positions(top).rowwise() - centre)).rowwise() + centre;
      const Vertex_matrix expected = (s * (m.V.rowwise() - centre)).rowwise() + centre;
      EXPECT_LT(fixtures::relative_error(h.refine_to_finest(top, scaled_coarse), expected), 1e-9)
          << name << " scale " << s;
    }
  }
}

TEST(MeshHierarchy, OpenMeshKeepsItsBorderAndIsReconstructed) {
  // An icosphere with a hole: the faces with a vertex above z = 0.7 removed.
  const Matrices sphere = fixtures::icosphere(4);
  std::vector<int> new_index(std::size_t(sphere.V.rows()), -1);
  Matrices m;
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    if (sphere.V(sphere.F(f, 0), 2) <= 0.7 && sphere.V(sphere.F(f, 1), 2) <= 0.7 &&
        sphere.V(sphere.F(f, 2), 2) <= 0.7)
      faces.push_back(sphere.F.row(f));
  for (auto& f : faces)
    for (int c = 0; c < 3; ++c) {
      int& i = new_index[std::size_t(f(c))];
      if (i < 0)
        i = int(std::count_if(new_index.begin(), new_index.end(), [](int j) { return j >= 0; }));
      f(c) = i;
    }
  const int n =
      int(std::count_if(new_index.begin(), new_index.end(), [](int j) { return j >= 0; }));
  m.V.resize(n, 3);
  for (std::size_t i = 0; i < new_index.size(); ++i)
    if (new_index[i] >= 0) m.V.row(new_index[i]) = sphere.V.row(Eigen::Index(i));
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) = faces[f];
  const fixtures::Mesh mesh = fixtures::to_mesh(m);
  std::vector<int> border;
  for (auto v : mesh.vertices())
    if (mesh.is_border(v)) border.push_back(int(std::size_t(v)));
  ASSERT_GT(border.size(), 10u);

  SMM::Hierarchy_options options;
  options.level_sizes = {400, 100};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  for (std::size_t k = 1; k < h.number_of_levels(); ++k) {
    for (int v : border)
      EXPECT_GE(h.index_in_level(k, v), 0) << "border vertex " << v << " removed";
    EXPECT_TRUE(is_manifold_mesh(h.faces(k), Eigen::Index(h.number_of_vertices(k)), false,
                                 euler_characteristic(m)));
  }
  EXPECT_LT(fixtures::relative_error(h.refine_to_finest(2, h.positions(2)), m.V), 1e-9);
}

TEST(MeshHierarchy, SmoothCoarseDeformationIsInterpolatedAndTheErrorShrinksWithRefinement) {
  // The coarse mesh is moved by a smooth field phi; the reconstructed fine mesh should follow
  // phi at the fine vertices, the closer the denser the coarse mesh.
  Matrices m;
  if (!sample_mesh("camel.off", m)) m = fixtures::icosphere(5);
  const double diagonal = bounding_box_diagonal(m.V);
  const Row centre = m.V.colwise().mean();
  const Vertex_matrix expected = smoothly_deformed(m.V, centre, diagonal, 0.05);
  const double displacement = (expected - m.V).rowwise().norm().mean();
  std::vector<double> errors;
  for (int coarse_size : {150, 600, 2400}) {
    SMM::Hierarchy_options options;
    options.level_sizes = {coarse_size};
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
    const Vertex_matrix fine =
        h.refine(1, smoothly_deformed(h.positions(1), centre, diagonal, 0.05));
    errors.push_back((fine - expected).rowwise().norm().mean() / displacement);
  }
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], 0.02) << "mean deviation from phi relative to the mean displacement";
}

TEST(MeshHierarchy, ProducesValidRingsAndManifoldLevelsOnSampleMeshes) {
  int tested = 0;
  for (const char* name :
       {"elephant.off", "fandisk.off", "hand.off", "camel.off", "cow.off", "knot1.off"}) {
    Matrices m;
    if (!sample_mesh(name, m)) continue;
    ++tested;
    const int chi = euler_characteristic(m);
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m));
    for (std::size_t k = 1; k < h.number_of_levels(); ++k) {
      EXPECT_TRUE(is_manifold_mesh(h.faces(k), Eigen::Index(h.number_of_vertices(k)), true, chi))
          << name << " level " << k;
      // Every recorded ring is star-shaped in its projection (valid mean value coordinates)
      // and its coordinates are those of the input positions.
      for (const SMM::Removed_vertex& r : h.removed_vertices(k)) {
        std::vector<Row> ring;
        for (int u : r.ring) ring.push_back(m.V.row(u));
        const auto c = SMM::compute_pyramid_coordinates(m.V.row(r.vertex), ring);
        ASSERT_TRUE(c) << name << ": vertex " << r.vertex << " has an invalid ring";
        for (std::size_t i = 0; i < ring.size(); ++i) {
          EXPECT_GE(r.coordinates.weights[i], 0) << name;
          EXPECT_NEAR(r.coordinates.weights[i], c->weights[i], 1e-12) << name;
        }
      }
    }
  }
  if (tested == 0) GTEST_SKIP() << "CGAL sample meshes (libcgal-demo) not installed";
}

// ---------------------------------------------------------------------------------------------
// Part boundaries

TEST(MeshHierarchy, PartBoundaryVerticesSurviveLonger) {
  Matrices m;
  if (!sample_mesh("elephant.off", m))
    m = fixtures::deformed_icosphere(4, Row(1, 0.6, 1.4), 0.01, 11, Row(0, 0, 0));
  // Two parts split by a plane through the centroid.
  const Row centre = m.V.colwise().mean();
  std::vector<int> labels(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    labels[std::size_t(i)] = m.V(i, 0) > centre.x() ? 1 : 0;
  std::vector<char> on_boundary(labels.size(), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      if (labels[std::size_t(a)] != labels[std::size_t(b)])
        on_boundary[std::size_t(a)] = on_boundary[std::size_t(b)] = 1;
    }
  const int boundary_count = int(std::count(on_boundary.begin(), on_boundary.end(), 1));
  ASSERT_GT(boundary_count, 20);

  // Mean removal step (0 = removed first, the survivors count as removed last) of the boundary
  // vertices, relative to the number of removals; and the fraction of them that survive.
  struct Survival {
    double mean_rank;
    double surviving;
  };
  auto survival = [&](double importance) {
    SMM::Hierarchy_options options;
    options.level_sizes = {int(m.V.rows() / 10)};
    options.part_boundary_importance = importance;
    const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options, labels);
    const auto& removed = h.removed_vertices(1);
    std::vector<double> rank(labels.size(), 1.0);
    for (std::size_t s = 0; s < removed.size(); ++s)
      rank[std::size_t(removed[s].vertex)] = double(s) / double(removed.size());
    Survival out{0, 0};
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (on_boundary[i]) {
        out.mean_rank += rank[i] / boundary_count;
        out.surviving += (h.index_in_level(1, int(i)) >= 0 ? 1.0 : 0.0) / boundary_count;
      }
    return out;
  };
  const Survival plain = survival(1);
  const Survival boosted = survival(SMM::Hierarchy_options().part_boundary_importance);
  EXPECT_GT(boosted.mean_rank, plain.mean_rank);
  EXPECT_GT(boosted.surviving, 2 * plain.surviving);
  EXPECT_GT(boosted.surviving, 0.1 * 2) << "twice the fraction of all vertices that survive";
}

// Connected components of each part (vertices joined by edges inside the part), by label, and
// the pairs of labels that share an edge.
struct Part_structure {
  std::map<int, int> components;
  std::set<std::pair<int, int>> adjacent;
  bool operator==(const Part_structure& o) const {
    return components == o.components && adjacent == o.adjacent;
  }
};

Part_structure part_structure(const Face_matrix& F, const std::vector<int>& labels) {
  std::vector<int> parent(labels.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int i) {
    return parent[i] == i ? i : parent[i] = find(parent[i]);
  };
  Part_structure p;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (labels[a] == labels[b])
        parent[find(a)] = find(b);
      else
        p.adjacent.insert(std::minmax(labels[a], labels[b]));
    }
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (find(int(i)) == int(i)) ++p.components[labels[i]];
  return p;
}

TEST(MeshHierarchy, PartsStayConnectedAndAdjacentOnEveryLevel) {
  Matrices m;
  if (!sample_mesh("elephant.off", m)) m = fixtures::icosphere(4);
  // Three parts by two planes.
  const Row centre = m.V.colwise().mean();
  std::vector<int> labels(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    labels[std::size_t(i)] = m.V(i, 0) > centre.x() ? 2 : (m.V(i, 1) > centre.y() ? 1 : 0);
  const Part_structure input = part_structure(m.F, labels);
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m), labels);
  for (std::size_t k = 1; k < h.number_of_levels(); ++k)
    EXPECT_TRUE(part_structure(h.faces(k), h.labels(k)) == input) << "level " << k;
}

TEST(MeshHierarchy, PartSegmentationCanBeRebuiltOnEveryLevel) {
  // Three connected parts of an irregular sphere: two caps and the band between them.
  const Matrices m = fixtures::deformed_icosphere(4, Row(1, 0.8, 1.5), 0.01, 3, Row(0, 0, 0));
  std::vector<int> labels(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    labels[std::size_t(i)] = m.V(i, 2) > 0.6 ? 2 : (m.V(i, 2) < -0.6 ? 0 : 1);
  const SMF::Part_segmentation finest(SMF::Discrete_geometry(m.V, m.F), labels);
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, two_levels(m), labels);
  for (std::size_t k = 1; k < h.number_of_levels(); ++k) {
    const SMF::Part_segmentation level(SMF::Discrete_geometry(h.positions(k), h.faces(k)),
                                       h.labels(k), finest.tree());
    EXPECT_EQ(level.number_of_parts(), finest.number_of_parts());
    EXPECT_EQ(level.tree(), finest.tree());
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input

void expect_invalid(const std::function<void()>& f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << message << "\"";
  } catch (const SMF::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

Matrices tetrahedron() {
  Matrices m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

TEST(MeshHierarchy, RefusesMeshesTooSmallToSimplify) {
  const Matrices t = tetrahedron();
  SMM::Hierarchy_options options;
  options.coarse_levels = 1;
  expect_invalid([&] { SMM::build_mesh_hierarchy(t.V, t.F, options); }, "too small");
  const Matrices s = fixtures::icosphere(1);  // 42 vertices: 4 -> then 0
  options.coarse_levels = 2;
  expect_invalid([&] { SMM::build_mesh_hierarchy(s.V, s.F, options); }, "too small for 2 levels");
}

TEST(MeshHierarchy, RefusesNonManifoldAndMalformedInput) {
  const Matrices t = tetrahedron();
  // A fifth face on edge 0-1: three faces on one edge.
  Matrices three_faces = t;
  three_faces.V.conservativeResize(5, 3);
  three_faces.V.row(4) << 0.5, -1, 0.2;
  three_faces.F.conservativeResize(5, 3);
  three_faces.F.row(4) << 0, 1, 4;
  expect_invalid([&] { SMM::build_mesh_hierarchy(three_faces.V, three_faces.F); }, "non-manifold");
  // Two tetrahedra sharing only vertex 0.
  Matrices pinched = t;
  pinched.V.conservativeResize(7, 3);
  pinched.V.bottomRows(3) << -1, 0, 0, 0, -1, 0, 0, 0, -1;
  pinched.F.conservativeResize(8, 3);
  pinched.F.bottomRows(4) << 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;
  expect_invalid([&] { SMM::build_mesh_hierarchy(pinched.V, pinched.F); }, "non-manifold");
  // Two triangles sharing only vertex 0 (a bow tie), as matrices and as a Surface_mesh.
  Matrices bow_tie;
  bow_tie.V.resize(5, 3);
  bow_tie.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  bow_tie.F.resize(2, 3);
  bow_tie.F << 0, 1, 2, 0, 3, 4;
  expect_invalid([&] { SMM::build_mesh_hierarchy(bow_tie.V, bow_tie.F); },
                 "vertex 0 is non-manifold");
  fixtures::Mesh bow_tie_mesh;
  std::vector<fixtures::Mesh::Vertex_index> v;
  for (Eigen::Index i = 0; i < 5; ++i)
    v.push_back(bow_tie_mesh.add_vertex(fixtures::Point(bow_tie.V(i, 0), bow_tie.V(i, 1), 0)));
  bow_tie_mesh.add_face(v[0], v[1], v[2]);
  bow_tie_mesh.add_face(v[0], v[3], v[4]);
  expect_invalid([&] { SMM::build_mesh_hierarchy(bow_tie_mesh); }, "vertex 0 is non-manifold");
  // A flipped face.
  Matrices flipped = t;
  flipped.F.row(3) << 1, 3, 2;
  expect_invalid([&] { SMM::build_mesh_hierarchy(flipped.V, flipped.F); }, "opposite orientations");
  Matrices out_of_range = t;
  out_of_range.F(2, 1) = 9;
  expect_invalid([&] { SMM::build_mesh_hierarchy(out_of_range.V, out_of_range.F); },
                 "outside 0..3");
  Matrices isolated = t;
  isolated.V.conservativeResize(5, 3);
  isolated.V.row(4) << 5, 5, 5;
  expect_invalid([&] { SMM::build_mesh_hierarchy(isolated.V, isolated.F); },
                 "vertex 4 is in no face");
  Matrices not_finite = t;
  not_finite.V(2, 1) = std::nan("");
  expect_invalid([&] { SMM::build_mesh_hierarchy(not_finite.V, not_finite.F); }, "non-finite");
  Matrices flat = t;
  flat.V.row(3) << 0.5, 0.5, 0;  // every face through vertex 3 ... face 1-2-3 has zero area
  expect_invalid([&] { SMM::build_mesh_hierarchy(flat.V, flat.F); }, "zero area");
  expect_invalid([&] { SMM::build_mesh_hierarchy(Vertex_matrix(0, 3), Face_matrix(0, 3)); },
                 "empty");
}

TEST(MeshHierarchy, RefusesLevelsThatCannotBeReached) {
  const Matrices m = fixtures::icosphere(3);  // 642 vertices
  SMM::Hierarchy_options options;
  options.level_sizes = {100};
  options.protected_vertices.resize(150);
  std::iota(options.protected_vertices.begin(), options.protected_vertices.end(), 0);
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); },
                 "150 vertices are protected");
  // A torus cannot become smaller than its smallest triangulation (7 vertices): the
  // simplification stops above the requested 5 vertices.
  Matrices torus;
  const int rings = 12, sides = 8;
  torus.V.resize(rings * sides, 3);
  torus.F.resize(2 * rings * sides, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const double a = 2 * M_PI * i / rings, b = 2 * M_PI * j / sides;
      torus.V.row(i * sides + j) << (2 + std::cos(b)) * std::cos(a),
          (2 + std::cos(b)) * std::sin(a), std::sin(b);
      const int p = i * sides + j, q = ((i + 1) % rings) * sides + j,
                r = ((i + 1) % rings) * sides + (j + 1) % sides, s = i * sides + (j + 1) % sides;
      torus.F.row(2 * p) << p, q, r;
      torus.F.row(2 * p + 1) << p, r, s;
    }
  options = SMM::Hierarchy_options();
  options.level_sizes = {5};
  expect_invalid([&] { SMM::build_mesh_hierarchy(torus.V, torus.F, options); },
                 "cannot be reached");

  // The automatic choice asks for 48, 24, 12 and 6 vertices and keeps the levels it reaches
  // (6 cannot be: the smallest torus triangulation has 7 vertices).
  SMM::Hierarchy_options automatic;
  automatic.level_ratio = 0.5;
  automatic.minimum_coarse_vertices = 4;
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(torus.V, torus.F, automatic);
  ASSERT_GE(h.number_of_levels(), 3u);
  ASSERT_LT(h.number_of_levels(), 5u);
  for (std::size_t k = 1; k < h.number_of_levels(); ++k)
    EXPECT_EQ(h.number_of_vertices(k), std::size_t(96 >> k));
  options.level_sizes = {48, 24, 12, 6};
  expect_invalid([&] { SMM::build_mesh_hierarchy(torus.V, torus.F, options); },
                 "cannot be reached");
  // A level with fewer vertices than are protected is dropped too.
  automatic.protected_vertices = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 95, 85, 75, 65};
  const SMM::Mesh_hierarchy p = SMM::build_mesh_hierarchy(torus.V, torus.F, automatic);
  EXPECT_LE(p.number_of_levels(), 3u);
  for (std::size_t k = 1; k < p.number_of_levels(); ++k)
    EXPECT_GE(p.number_of_vertices(k), automatic.protected_vertices.size());
}

TEST(MeshHierarchy, RefusesInvalidOptionsAndArguments) {
  const Matrices m = fixtures::icosphere(2);
  SMM::Hierarchy_options options;
  options.level_ratio = 1.5;
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); }, "level_ratio");
  options = SMM::Hierarchy_options();
  options.level_sizes = {50, 80};
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); }, "must decrease");
  options = SMM::Hierarchy_options();
  options.coarse_levels = -1;
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); }, "coarse_levels");
  options = SMM::Hierarchy_options();
  options.protected_vertices = {int(m.V.rows())};
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); }, "protected vertex 162");
  options = SMM::Hierarchy_options();
  options.part_boundary_importance = 0.5;
  expect_invalid([&] { SMM::build_mesh_hierarchy(m.V, m.F, options); }, "part_boundary_importance");
  expect_invalid(
      [&] {
        SMM::build_mesh_hierarchy(m.V, m.F, SMM::Hierarchy_options(), std::vector<int>(5, 0));
      },
      "5 part labels");

  options = SMM::Hierarchy_options();
  options.level_sizes = {40};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  expect_invalid([&] { h.refine(1, Vertex_matrix::Zero(39, 3)); }, "expects 40 positions");
  expect_invalid([&] { h.refine(0, m.V); }, "needs a coarse level");
  expect_invalid([&] { h.refine(2, h.positions(1)); }, "no level 2");
  Vertex_matrix not_finite = h.positions(1);
  not_finite(3, 0) = INFINITY;
  expect_invalid([&] { h.refine(1, not_finite); }, "non-finite");
  expect_invalid([&] { h.index_in_level(1, -1); }, "not an input vertex");
  expect_invalid([&] { h.restrict_to_level(1, Vertex_matrix::Zero(10, 3)); },
                 "one entry per input vertex");
}

TEST(MeshHierarchy, CollapsedCoarsePositionsGiveFiniteFinePositions) {
  const Matrices m = fixtures::icosphere(3);
  SMM::Hierarchy_options options;
  options.level_sizes = {60};
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, options);
  const Vertex_matrix point = Vertex_matrix::Constant(60, 3, 1.5);
  const Vertex_matrix fine = h.refine(1, point);
  EXPECT_TRUE(fine.allFinite());
  EXPECT_LT(max_row_distance(fine, Vertex_matrix::Constant(fine.rows(), 3, 1.5)), 1e-12);
}

}  // namespace
