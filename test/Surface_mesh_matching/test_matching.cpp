// The matcher: recovery of known motions between differently sampled shapes, single level and
// coarse to fine, monotone stages, correspondences on the target (as its point map sees it, on a
// Polyhedron_3), priors and curves on coarse levels, bad input.
#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>

#include <CGAL/Polygon_mesh_processing/distance.h>

#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <array>
#include <iostream>
#include <mutex>
#include <stdexcept>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using SMF::Vertex_matrix;

namespace {

// An ellipsoid with semi-axes (1.6, 1, 0.7) sampled by a subdivided icosahedron.
fixtures::Matrices ellipsoid(int levels) {
  fixtures::Matrices m = fixtures::icosphere(levels);
  m.V.col(0) *= 1.6;
  m.V.col(2) *= 0.7;
  return m;
}

// A shape of revolution about z (semi-axes 1, 1, 0.6): a turn about z does not change it.
fixtures::Matrices spheroid(int levels) {
  fixtures::Matrices m = fixtures::icosphere(levels);
  m.V.col(2) *= 0.6;
  return m;
}

double rms(const Vertex_matrix& a, const Vertex_matrix& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

// The points of a Polyhedron_3 moved by a fixed offset: a target seen elsewhere than it is stored.
struct Translated_point_map {
  using key_type = boost::graph_traits<fixtures::Polyhedron>::vertex_descriptor;
  using value_type = fixtures::Point;
  using reference = fixtures::Point;
  using category = boost::readable_property_map_tag;
  fixtures::Kernel::Vector_3 offset;
  friend fixtures::Point get(const Translated_point_map& map, key_type v) { return v->point() + map.offset; }
};

}  // namespace

TEST(MatchMeshes, RefinedDetailPokingThroughIsSmoothedOutLocally) {
  // A flat ellipsoid whose top vertex pokes through the lower sheet, as a finer level's detail
  // can after a refinement: the new pairs are smoothed out, the far side is left as it was,
  // and a pair the template already had is left too.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  Eigen::Index top = 0;
  m.V.col(2).maxCoeff(&top);
  Vertex_matrix X = m.V;
  X(top, 2) -= 0.3;
  using Guard = SMF::internal::Self_intersection_guard;
  ASSERT_FALSE(Guard::intersecting_pairs(X, m.F).empty());
  Vertex_matrix smoothed = X;
  EXPECT_EQ(SMM::internal::smooth_out_new_intersections(smoothed, m.F, m.V), 0u);
  EXPECT_TRUE(Guard::intersecting_pairs(smoothed, m.F).empty());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if ((m.V.row(i) - m.V.row(top)).norm() > 0.8) EXPECT_EQ(smoothed.row(i), X.row(i)) << "vertex " << i;
  Vertex_matrix kept = X;
  EXPECT_EQ(SMM::internal::smooth_out_new_intersections(kept, m.F, X), 0u);
  EXPECT_EQ(kept, X);
}

TEST(MatchMeshes, RigidPriorRecoversARigidMotionBetweenDifferentSamplings) {
  // A vertex-based distance lets vertices slide along the surface towards target samples, so
  // the pose is judged by the best rigid fit of the result and the fit to the target surface.
  const fixtures::Matrices rest = ellipsoid(2);
  const Eigen::Matrix3d R = fixtures::rotation(25, {0.3, 1, 0.2});
  const Eigen::RowVector3d t(0.3, -0.2, 0.15);
  fixtures::Matrices moved = ellipsoid(3);  // four times as many vertices, other positions
  moved.V = fixtures::rigidly_moved(moved.V, R, t);
  fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(moved);
  SMF::Quasi_rigid_prior prior;
  const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior);
  ASSERT_TRUE(r.ok()) << SMF::to_string(r.status);
  const Vertex_matrix result = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
  const double diagonal = SMF::Discrete_geometry(moved.V, moved.F).bounding_box_diagonal();
  const Eigen::Matrix4d fit = Eigen::umeyama(rest.V.transpose(), result.transpose(), false);
  const double angle_error = Eigen::AngleAxisd(fit.topLeftCorner<3, 3>() * R.transpose()).angle() * 180 / M_PI;
  EXPECT_LT(angle_error, 2.0);
  EXPECT_LT((fit.topRightCorner<3, 1>().transpose() - t).norm(), 0.03 * diagonal);
  EXPECT_LT(CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                template_mesh, target, 1e-4 * diagonal),
            0.02 * diagonal);
  EXPECT_LT(r.final_distance, 0.5 * r.initial_distance);
  // The correspondence lies on the target, next to the deformed vertex.
  ASSERT_EQ(r.correspondence.size(), std::size_t(rest.V.rows()));
  for (std::size_t i = 0; i < r.correspondence.size(); ++i) {
    const auto& c = r.correspondence[i];
    EXPECT_NEAR(c.barycentric[0] + c.barycentric[1] + c.barycentric[2], 1.0, 1e-9);
    EXPECT_LT((c.point - result.row(Eigen::Index(i))).norm(), 0.02 * diagonal);
  }
  // Without the result's evaluation the flow ends where it did, with nothing evaluated.
  fixtures::Mesh unevaluated = fixtures::to_mesh(rest);
  SMM::Matching_options no_evaluation;
  no_evaluation.evaluate_result = false;
  SMF::Quasi_rigid_prior same_prior;
  const SMM::Matching_result u = SMM::match_meshes(unevaluated, target, same_prior, no_evaluation);
  EXPECT_EQ(SMF::Discrete_geometry::from_mesh(unevaluated).positions(), result);
  EXPECT_TRUE(u.correspondence.empty());
  EXPECT_EQ(u.initial_distance, 0);
  EXPECT_EQ(u.final_distance, 0);
}

TEST(MatchMeshes, CorrespondenceLiesOnThePolyhedronTargetItsPointMapGives) {
  // The target's points read through its vertex_point_map (stored points shifted by 0.3, 7% of
  // the diagonal): the closest points are taken on the shifted target the flow went to.
  const fixtures::Matrices rest = ellipsoid(1);
  fixtures::Matrices stored = ellipsoid(2);
  stored.V = fixtures::rigidly_moved(stored.V, fixtures::rotation(10, {0, 1, 0}), Eigen::RowVector3d::Zero());
  fixtures::Polyhedron template_mesh = fixtures::to_mesh<fixtures::Polyhedron>(rest);
  const fixtures::Polyhedron target_mesh = fixtures::to_mesh<fixtures::Polyhedron>(stored);
  const Translated_point_map seen{fixtures::Kernel::Vector_3(0.2, -0.2, 0.1)};
  SMF::Quasi_rigid_prior prior;
  const SMM::Matching_result r = SMM::match_meshes(template_mesh, target_mesh, prior, SMM::Matching_options(),
                                                   CGAL::parameters::default_values(),
                                                   CGAL::parameters::vertex_point_map(seen));
  ASSERT_TRUE(r.ok()) << SMF::to_string(r.status);
  EXPECT_LT(r.final_distance, r.initial_distance);  // 0.56 -> 0.39: the samplings differ (42 and 162 vertices)
  const Vertex_matrix result = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
  const double diagonal = SMF::Discrete_geometry(stored.V, stored.F).bounding_box_diagonal();
  const auto face_index = CGAL::get_initialized_face_index_map(target_mesh);
  std::vector<boost::graph_traits<fixtures::Polyhedron>::face_descriptor> face_of_index(num_faces(target_mesh));
  for (auto f : faces(target_mesh)) face_of_index[get(face_index, f)] = f;
  auto seen_at = [&](boost::graph_traits<fixtures::Polyhedron>::vertex_descriptor v) {
    const fixtures::Point p = get(seen, v);
    return Eigen::RowVector3d(p.x(), p.y(), p.z());
  };
  ASSERT_EQ(r.correspondence.size(), std::size_t(rest.V.rows()));
  for (std::size_t i = 0; i < r.correspondence.size(); ++i) {
    const SMM::Surface_location& c = r.correspondence[i];
    ASSERT_LT(c.face, face_of_index.size());
    const auto h = halfedge(face_of_index[c.face], target_mesh);
    const Eigen::RowVector3d on_face = c.barycentric[0] * seen_at(source(h, target_mesh)) +
                                       c.barycentric[1] * seen_at(target(h, target_mesh)) +
                                       c.barycentric[2] * seen_at(target(next(h, target_mesh), target_mesh));
    EXPECT_LT((c.point - on_face).norm(), 1e-9 * diagonal) << "vertex " << i;
    EXPECT_LT((c.point - result.row(Eigen::Index(i))).norm(), 0.02 * diagonal) << "vertex " << i;
  }
}

TEST(MatchMeshes, EveryStageDecreasesTheEnergyAndTheVisitorSeesEachStep) {
  const fixtures::Matrices rest = ellipsoid(2);
  fixtures::Matrices moved = ellipsoid(3);
  moved.V = fixtures::rigidly_moved(moved.V, fixtures::rotation(10, {0, 0, 1}), {0.1, 0, 0});
  fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(moved);
  for (int prior_kind = 0; prior_kind < 3; ++prior_kind) {
    fixtures::Mesh m = template_mesh;
    std::vector<double> energies;
    int steps_seen = 0;
    auto np = CGAL::parameters::visitor([&](const SMF::Flow_step&) { ++steps_seen; return true; });
    SMM::Matching_result r;
    if (prior_kind == 0) { SMF::L2_prior p; r = SMM::match_meshes(m, target, p, SMM::Matching_options(), np); }
    if (prior_kind == 1) { SMF::Quasi_rigid_prior p; r = SMM::match_meshes(m, target, p, SMM::Matching_options(), np); }
    if (prior_kind == 2) { SMF::Sobolev_prior<> p(1e-3); r = SMM::match_meshes(m, target, p, SMM::Matching_options(), np); }
    ASSERT_TRUE(r.ok()) << prior_kind;
    EXPECT_EQ(steps_seen, r.iterations) << prior_kind;
    for (const SMF::Flow_result& s : r.stages) EXPECT_LE(s.final_energy, s.initial_energy) << prior_kind;
    EXPECT_LT(r.final_distance, r.initial_distance) << prior_kind;
  }
}

TEST(MatchMeshes, LandmarksResolveWhatTheDistanceCannotSee) {
  // A shape of revolution about z turned by 90 degrees about z: the distance cannot tell the
  // turn (the surfaces coincide), the landmarks can.
  const fixtures::Matrices rest = spheroid(2);
  fixtures::Matrices moved = spheroid(3);
  const Eigen::Matrix3d R = fixtures::rotation(90, {0, 0, 1});
  moved.V = fixtures::rigidly_moved(moved.V, R, Eigen::RowVector3d::Zero());
  const Vertex_matrix truth = fixtures::rigidly_moved(rest.V, R, Eigen::RowVector3d::Zero());
  auto landmark_error = [&](bool with_landmarks) {
    fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(moved);
    SMM::Matching_options options;
    for (int v : {0, 3, 7, 11})
      if (with_landmarks) options.landmarks.push_back({v, truth.row(v)});
    SMF::Quasi_rigid_prior prior;
    EXPECT_TRUE(SMM::match_meshes(template_mesh, target, prior, options).ok());
    const Vertex_matrix result = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
    double e = 0;
    for (int v : {0, 3, 7, 11}) e += (result.row(v) - truth.row(v)).norm() / 4;
    return e;
  };
  const double with = landmark_error(true), without = landmark_error(false);
  EXPECT_GT(without, 0.3 * SMF::Discrete_geometry(moved.V, moved.F).bounding_box_diagonal());
  EXPECT_LT(with, 0.1 * without);
  EXPECT_LT(with, 0.03 * SMF::Discrete_geometry(moved.V, moved.F).bounding_box_diagonal());
}

TEST(MatchMeshes, CurvesActOnTheCoarseLevelToo) {
  // The spheroid turned by 90 degrees about z again, now with a curve: a band of template
  // vertices along a meridian, whose target is that band turned. The finer level takes no step,
  // so whatever brings the band to its curve happened on the coarse level.
  const fixtures::Matrices rest = spheroid(4);
  fixtures::Matrices moved = spheroid(4);
  const Eigen::Matrix3d R = fixtures::rotation(90, {0, 0, 1});
  moved.V = fixtures::rigidly_moved(moved.V, R, Eigen::RowVector3d::Zero());
  const Vertex_matrix truth = fixtures::rigidly_moved(rest.V, R, Eigen::RowVector3d::Zero());
  std::vector<int> band;
  for (int v = 0; v < rest.V.rows(); ++v)
    if (std::abs(rest.V(v, 1)) < 0.15 && rest.V(v, 0) > 0) band.push_back(v);
  Vertex_matrix curve(Eigen::Index(band.size()), 3);
  for (std::size_t k = 0; k < band.size(); ++k) curve.row(Eigen::Index(k)) = truth.row(band[k]);
  const double diagonal = SMF::Discrete_geometry(moved.V, moved.F).bounding_box_diagonal();
  auto band_error = [&](bool with_curve) {
    fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(moved);
    SMM::Matching_options options;
    options.levels = 2;
    options.refinement_iterations = 0;
    if (with_curve) options.curves.push_back({band, curve, 1.0});
    SMF::Quasi_rigid_prior prior;
    const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior, options);
    EXPECT_TRUE(r.ok()) << SMF::to_string(r.status);
    EXPECT_EQ(r.levels.size(), 2u);
    EXPECT_EQ(r.levels.back().iterations, 0);
    const Vertex_matrix result = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
    double e = 0;
    for (int v : band) e += (result.row(v) - truth.row(v)).norm() / double(band.size());
    return e;
  };
  const double with = band_error(true), without = band_error(false);
  std::cout << "band error / diagonal: with the curve " << with / diagonal << ", without " << without / diagonal << "\n";
  EXPECT_GT(without, 0.2 * diagonal);
  EXPECT_LT(with, 0.1 * without);
  EXPECT_LT(with, 0.03 * diagonal);
}

TEST(MatchMeshes, CoarseToFineRecoversARigidMotionAndKeepsLandmarks) {
  // Two levels of each mesh: the coarse pair finds the motion, the fine pair refines it; the
  // landmark vertices are kept on the coarse level and land on their targets.
  const fixtures::Matrices rest = ellipsoid(4);
  fixtures::Matrices moved = ellipsoid(5);
  const Eigen::Matrix3d R = fixtures::rotation(25, {0.3, 1, 0.2});
  const Eigen::RowVector3d t(0.3, -0.2, 0.15);
  moved.V = fixtures::rigidly_moved(moved.V, R, t);
  const Vertex_matrix truth = fixtures::rigidly_moved(rest.V, R, t);
  fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(moved);
  SMM::Matching_options options;
  options.levels = 2;
  for (int v : {0, 3, 7, 11, 100}) options.landmarks.push_back({v, truth.row(v)});
  int coarse_steps = 0;
  auto np = CGAL::parameters::visitor([&](const SMF::Flow_step& s) {
    coarse_steps += s.positions->rows() < rest.V.rows();
    return true;
  });
  SMF::Quasi_rigid_prior prior;
  const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior, options, np);
  ASSERT_TRUE(r.ok()) << SMF::to_string(r.status);
  ASSERT_EQ(r.levels.size(), 2u);
  EXPECT_EQ(r.levels[0].template_vertices, 256);  // 10% of 2562
  EXPECT_EQ(r.levels[0].target_vertices, std::lround(256.0 * 10242 / 2562));  // the same share
  EXPECT_EQ(r.levels[1].template_vertices, rest.V.rows());
  EXPECT_EQ(coarse_steps, r.levels[0].iterations);
  const Vertex_matrix result = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
  const double diagonal = SMF::Discrete_geometry(moved.V, moved.F).bounding_box_diagonal();
  const Eigen::Matrix4d fit = Eigen::umeyama(rest.V.transpose(), result.transpose(), false);
  EXPECT_LT(Eigen::AngleAxisd(fit.topLeftCorner<3, 3>() * R.transpose()).angle() * 180 / M_PI, 2.0);
  EXPECT_LT((fit.topRightCorner<3, 1>().transpose() - t).norm(), 0.01 * diagonal);
  for (const SMM::Landmark& l : options.landmarks)
    EXPECT_LT((result.row(l.vertex) - l.target).norm(), 0.03 * diagonal) << l.vertex;
  EXPECT_LT(r.final_distance, 0.5 * r.initial_distance);
}

TEST(MatchMeshes, TargetLevelsFollowTheTemplateLevelsTheRulesReach) {
  // The template's 300 landmarks outnumber its planned 256-vertex level, which is dropped; the
  // target, an open strip whose vertices are all on the border, could not be simplified to its
  // proportional level: the match runs on a single level instead of failing.
  const fixtures::Matrices rest = ellipsoid(4);
  fixtures::Matrices strip;
  const int n = 400;
  strip.V.resize(2 * n, 3);
  strip.F.resize(2 * (n - 1), 3);
  for (int i = 0; i < n; ++i) {
    strip.V.row(i) << -1.6 + 3.2 * i / (n - 1), 0, 0;
    strip.V.row(n + i) << -1.6 + 3.2 * i / (n - 1), 0.3, 0;
  }
  for (int i = 0; i + 1 < n; ++i) {
    strip.F.row(2 * i) << i, i + 1, n + i + 1;
    strip.F.row(2 * i + 1) << i, n + i + 1, n + i;
  }
  fixtures::Mesh template_mesh = fixtures::to_mesh(rest), target = fixtures::to_mesh(strip);
  SMM::Matching_options options;
  options.iterations_per_stage = 2;
  options.implicit_iterations = 0;
  options.hierarchy.minimum_coarse_vertices = 200;  // plans a level of 10%, 256 vertices
  for (int v = 0; v < 300; ++v) options.landmarks.push_back({v * 8, rest.V.row(v * 8)});
  SMF::Quasi_rigid_prior prior;
  SMM::Matching_result r;
  ASSERT_NO_THROW(r = SMM::match_meshes(template_mesh, target, prior, options));
  ASSERT_EQ(r.levels.size(), 1u);
  EXPECT_EQ(r.levels[0].template_vertices, rest.V.rows());
  EXPECT_EQ(r.levels[0].target_vertices, strip.V.rows());
  // With levels asked for, the unreachable template level is refused as before.
  options.levels = 2;
  EXPECT_THROW(SMM::match_meshes(template_mesh, target, prior, options), SMF::Invalid_input);
}

TEST(Parallel, InvokeRunsEveryTaskAndRethrowsTheFirstFailure) {
  // The failure of the first failing task in argument order, whichever thread ran it.
  std::array<int, 3> ran{};
  try {
    SMM::internal::parallel_invoke([&] { ran[0] = 1; },
                                   [&] {
                                     ran[1] = 1;
                                     throw std::runtime_error("second");
                                   },
                                   [&] {
                                     ran[2] = 1;
                                     throw std::logic_error("third");
                                   });
    ADD_FAILURE() << "nothing was rethrown";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "second");
  }
  EXPECT_EQ(ran, (std::array<int, 3>{1, 1, 1}));
  int sum = 0;
  std::mutex m;
  SMM::internal::parallel_invoke([&] { std::lock_guard<std::mutex> l(m); sum += 1; },
                                 [&] { std::lock_guard<std::mutex> l(m); sum += 2; });
  EXPECT_EQ(sum, 3);
}

TEST(MatchMeshes, ArticulatedPriorIsRestrictedToEachLevel) {
  // Two parts (x < 0.2 and beyond): on a coarse level the prior's segmentation has the level's
  // vertices, the restricted labels and the same part tree.
  fixtures::Matrices m = ellipsoid(4);
  std::vector<int> labels(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) labels[std::size_t(i)] = m.V(i, 0) > 0.2 ? 7 : 3;
  const SMF::Discrete_geometry rest(m.V, m.F);
  const SMF::Quasi_articulated_prior prior{SMF::Part_segmentation(rest, labels)};
  EXPECT_EQ(SMM::Prior_on_levels<SMF::Quasi_articulated_prior>::labels(prior), labels);
  const SMM::Mesh_hierarchy h = SMM::build_mesh_hierarchy(m.V, m.F, SMM::Hierarchy_options(), labels);
  ASSERT_GE(h.number_of_levels(), 2u);
  const SMF::Discrete_geometry coarse(h.positions(1), h.faces(1));
  bool ran = false;
  SMM::Prior_on_levels<SMF::Quasi_articulated_prior>::on_level(prior, h, 1, coarse, [&](auto& on_level) {
    ran = true;
    EXPECT_EQ(on_level.segmentation().number_of_vertices(), int(h.number_of_vertices(1)));
    EXPECT_EQ(on_level.segmentation().vertex_labels(), h.restrict_to_level(1, labels));
    EXPECT_EQ(on_level.segmentation().tree(), prior.segmentation().tree());
    on_level.update(coarse);  // a valid prior on the coarse mesh
  });
  EXPECT_TRUE(ran);
}

TEST(BadInput, MatcherRejectsBadLandmarksCurvesAndEmptyStages) {
  fixtures::Mesh a = fixtures::to_mesh(ellipsoid(1)), b = fixtures::to_mesh(ellipsoid(2));
  SMF::L2_prior prior;
  SMM::Matching_options options;
  options.landmarks.push_back({1000, Eigen::RowVector3d::Zero()});
  EXPECT_THROW(SMM::match_meshes(a, b, prior, options), SMF::Invalid_input);
  options.landmarks.clear();
  options.curves.push_back({{0, 1000}, Vertex_matrix::Zero(2, 3), 1.0});
  EXPECT_THROW(SMM::match_meshes(a, b, prior, options), SMF::Invalid_input);  // vertex out of range
  options.curves = {{{0, 1}, Vertex_matrix::Zero(2, 3), -1.0}};
  EXPECT_THROW(SMM::match_meshes(a, b, prior, options), SMF::Invalid_input);  // negative weight
  options.curves = {{{}, Vertex_matrix::Zero(2, 3), 1.0}};
  EXPECT_THROW(SMM::match_meshes(a, b, prior, options), SMF::Invalid_input);  // empty chain
  options.curves.clear();
  options.stages.clear();
  EXPECT_THROW(SMM::match_meshes(a, b, prior, options), SMF::Invalid_input);
  fixtures::Mesh empty;
  EXPECT_THROW(SMM::match_meshes(a, empty, prior), SMF::Invalid_input);
  SMM::Matching_options levels;
  levels.levels = 3;  // 42 vertices cannot have levels of 4 and 0 vertices
  EXPECT_THROW(SMM::match_meshes(a, b, prior, levels), SMF::Invalid_input);
  levels.levels = -1;
  EXPECT_THROW(SMM::match_meshes(a, b, prior, levels), SMF::Invalid_input);
  SMM::Matching_options grid;
  grid.precomputed_grid = true;  // with the symmetric pseudo-Hausdorff distance
  EXPECT_THROW(SMM::match_meshes(a, b, prior, grid), SMF::Invalid_input);
  grid.distance = SMM::Matching_distance::pseudo_l2_one_sided;
  grid.grid_spacing = 0;
  EXPECT_THROW(SMM::match_meshes(a, b, prior, grid), SMF::Invalid_input);
}

TEST(MatchMeshes, PrecomputedGridEndsWhereTheExactOneSidedDistanceDoes) {
  // A partial template (the ellipsoid's upper part, turned 10 degrees and shifted) onto the
  // whole ellipsoid, differently sampled, with the one-sided distances: the flows on the grid
  // (half an edge length) end within 1% of the diagonal (RMS) of the exact flows' results, and
  // as close to the target surface.
  fixtures::Matrices whole = ellipsoid(2);
  std::vector<int> kept(std::size_t(whole.V.rows()), -1);
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < whole.F.rows(); ++f)
    if (whole.V(whole.F(f, 0), 2) > -0.2 && whole.V(whole.F(f, 1), 2) > -0.2 && whole.V(whole.F(f, 2), 2) > -0.2)
      faces.push_back(whole.F.row(f));
  fixtures::Matrices part;
  part.V.resize(0, 3);
  part.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      int& k = kept[std::size_t(faces[f](c))];
      if (k < 0) {
        part.V.conservativeResize(part.V.rows() + 1, 3);
        part.V.row(k = int(part.V.rows()) - 1) = whole.V.row(faces[f](c));
      }
      part.F(Eigen::Index(f), c) = k;
    }
  part.V = fixtures::rigidly_moved(part.V, fixtures::rotation(10, {0.2, 1, 0.3}), {0.1, -0.05, 0.05});
  const fixtures::Mesh target = fixtures::to_mesh(ellipsoid(3));
  const double diagonal = SMF::Discrete_geometry::from_mesh(target).bounding_box_diagonal();
  for (SMM::Matching_distance distance :
       {SMM::Matching_distance::pseudo_l2_one_sided, SMM::Matching_distance::pseudo_hausdorff_one_sided}) {
    auto match = [&](bool precomputed_grid) {
      fixtures::Mesh template_mesh = fixtures::to_mesh(part);
      SMF::Quasi_rigid_prior prior;
      SMM::Matching_options options;
      options.distance = distance;
      options.levels = 1;
      options.precomputed_grid = precomputed_grid;
      const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior, options);
      EXPECT_TRUE(r.ok()) << SMF::to_string(r.status);
      EXPECT_LT(r.final_distance, 0.5 * r.initial_distance);
      std::vector<fixtures::Point> points;
      for (auto v : vertices(template_mesh)) points.push_back(template_mesh.point(v));
      return std::pair(SMF::Discrete_geometry::from_mesh(template_mesh).positions(),
                       CGAL::Polygon_mesh_processing::max_distance_to_triangle_mesh<CGAL::Sequential_tag>(points, target));
    };
    const auto [exact, exact_gap] = match(false);
    const auto [on_grid, grid_gap] = match(true);
    EXPECT_LT(rms(exact, on_grid), 0.01 * diagonal) << int(distance);
    EXPECT_LT(grid_gap, exact_gap + 0.005 * diagonal) << int(distance);
  }
}

TEST(MatchMeshes, PriorScheduleSwitchesToItsSecondPriorOnTheInputPair) {
  // A sphere onto an ellipsoid, the quasi-rigid prior's stages cut short (20 steps each): alone
  // it ends far off (Hausdorff 0.32), and a schedule that goes on under H1 fits the ellipsoid
  // (0.08). Without final steps the schedule's match is the first prior's, bit for bit.
  const fixtures::Matrices sphere = fixtures::icosphere(2);
  const fixtures::Matrices target_matrices = ellipsoid(3);
  const fixtures::Mesh target = fixtures::to_mesh(target_matrices);
  SMM::Matching_options options;
  options.levels = 1;
  options.iterations_per_stage = 20;
  auto match = [&](auto& prior, const SMM::Matching_options& o) {
    fixtures::Mesh m = fixtures::to_mesh(sphere);
    int steps = 0;
    const SMM::Matching_result r = SMM::match_meshes(
        m, target, prior, o, CGAL::parameters::visitor([&](const SMF::Flow_step&) { ++steps; return true; }));
    EXPECT_EQ(steps, r.iterations);
    return std::make_pair(r, SMF::Discrete_geometry::from_mesh(m).positions());
  };
  SMF::Quasi_rigid_prior rigid;
  SMF::Sobolev_prior<> h1(1e-2);
  const auto [alone, alone_positions] = match(rigid, options);
  ASSERT_TRUE(alone.ok());
  EXPECT_EQ(alone.final_phase.iterations, 0);

  SMM::Prior_schedule schedule(rigid, h1);
  SMM::Matching_options no_final = options;
  no_final.final_iterations = no_final.final_implicit_iterations = 0;
  const auto [same, same_positions] = match(schedule, no_final);
  EXPECT_EQ(same_positions, alone_positions);
  EXPECT_EQ(same.final_phase.iterations, 0);

  options.final_iterations = 300;
  const auto [scheduled, scheduled_positions] = match(schedule, options);
  ASSERT_TRUE(scheduled.ok()) << SMF::to_string(scheduled.status);
  EXPECT_GT(scheduled.final_phase.iterations, 0);
  EXPECT_EQ(scheduled.iterations, alone.iterations + scheduled.final_phase.iterations);
  // the final phase's flows (the last two stages) each decrease the energy
  ASSERT_GE(scheduled.stages.size(), 2u);
  for (std::size_t k = scheduled.stages.size() - 2; k < scheduled.stages.size(); ++k)
    EXPECT_LE(scheduled.stages[k].final_energy, scheduled.stages[k].initial_energy);
  EXPECT_LT(scheduled.final_distance, alone.final_distance);
  auto hausdorff = [&](const Vertex_matrix& X) {
    fixtures::Matrices m = sphere;
    m.V = X;
    return CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
        fixtures::to_mesh(m), target, 1e-4);
  };
  EXPECT_LT(hausdorff(scheduled_positions), 0.5 * hausdorff(alone_positions));

  SMM::Matching_options negative = options;
  negative.final_iterations = -1;
  fixtures::Mesh m = fixtures::to_mesh(sphere);
  EXPECT_THROW(SMM::match_meshes(m, target, schedule, negative), SMF::Invalid_input);
}
