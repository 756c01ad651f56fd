// Layer 2 integrators and the fairing application: exact recoveries, monotone energies,
// analytic rates, invariances, the visitor, the self-intersection guard and bad input.
#include <CGAL/Surface_mesh_flows/Area_energy.h>
#include <CGAL/Surface_mesh_flows/Energy_sum.h>
#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Point_constraint_energy.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Volume_controlled_prior.h>
#include <CGAL/Surface_mesh_flows/explicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_fairing.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>

#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "Mesh_noise.h"
#include "expect_invalid.h"
#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

namespace SMF = CGAL::Surface_mesh_flows;
using SMF::Discrete_geometry;
using SMF::Vertex_matrix;

namespace {

fixtures::Matrices shifted_sphere(int levels) {
  fixtures::Matrices m = fixtures::icosphere(levels);
  m.V.col(1) *= 1.6;  // an ellipsoid, so rotations are visible in the energy
  m.V.rowwise() += Eigen::RowVector3d(0.5, 0.2, -0.3);
  return m;
}

// A user-defined energy (a model of FlowEnergy written outside the library): a mass-weighted
// anchor to the initial positions, so that the area flow smooths without collapsing:
// E = A(X) + w sum_i M0_ii |x_i - x0_i|^2.
class Anchored_area_energy {
public:
  Anchored_area_energy(const Discrete_geometry& g, double weight)
      : anchor_(SMF::Point_constraint_energy::all_vertices(g.positions(), weight * g.mass())) {}
  double value(const Discrete_geometry& g) const { return sum_.value(g); }
  void differential(const Discrete_geometry& g, Vertex_matrix& dE) const { sum_.differential(g, dE); }
  void linearization(const Discrete_geometry& g, SMF::Sparse_matrix& A, Vertex_matrix& B) const {
    sum_.linearization(g, A, B);
  }

private:
  SMF::Area_energy area_;
  SMF::Point_constraint_energy anchor_;
  SMF::Energy_sum<SMF::Area_energy, SMF::Point_constraint_energy> sum_{area_, anchor_};
};

bool non_increasing(double initial, const std::vector<double>& e) {
  double previous = initial;
  for (double x : e) {
    if (!(x <= previous)) return false;
    previous = x;
  }
  return true;
}

}  // namespace

TEST(ExplicitFlow, RigidPriorRecoversRigidMotionsExactly) {
  const fixtures::Matrices m = shifted_sphere(3);
  Discrete_geometry rest(m.V, m.F);
  SMF::Flow_options options;
  options.relative_energy_tolerance = 0;
  options.gradient_tolerance = 1e-14;
  const double diagonal = rest.bounding_box_diagonal();
  // A translation is in the prior's cheap subspace: recovered in a few steps even with a tiny
  // penalty. A finite rotation is not exactly a linear field, so the non-rigid rest must
  // converge too, at the pace the penalty ratio allows (explicit steps are limited by the
  // amplified rigid part): a moderate penalty.
  struct Case {
    Eigen::Matrix3d R;
    Eigen::RowVector3d t;
    double penalty;
    int iterations;
  };
  for (const Case& c : {Case{Eigen::Matrix3d::Identity(), {0.4, -0.3, 0.8}, 1e-4, 50},
                        Case{fixtures::rotation(50, {1, 2, 0.5}), {0.4, -0.3, 0.8}, 0.05, 3000}}) {
    const Vertex_matrix target = fixtures::rigidly_moved(m.V, c.R, c.t);
    const auto energy = SMF::Point_constraint_energy::all_vertices(target, rest.mass());
    Discrete_geometry g = rest;
    SMF::Quasi_rigid_prior prior(SMF::Quasi_rigid_penalties{c.penalty, c.penalty, c.penalty});
    const SMF::Flow_result r = SMF::explicit_euler_flow(
        g, energy, prior, options, CGAL::parameters::number_of_iterations(c.iterations));
    // at the rounding floor no step can lower the energy any more: `stalled` is an honest end
    ASSERT_TRUE(r.ok() || r.status == SMF::Flow_status::stalled) << SMF::to_string(r.status);
    EXPECT_LT((g.positions() - target).rowwise().norm().maxCoeff(), 1e-9 * diagonal)
        << "penalty " << c.penalty << " after " << r.iterations << " steps";
  }
}

TEST(ImplicitFlow, RigidPriorRecoversATranslationAndRotationMatrixFree) {
  const fixtures::Matrices m = shifted_sphere(2);
  Discrete_geometry g(m.V, m.F);
  const Vertex_matrix target =
      fixtures::rigidly_moved(m.V, fixtures::rotation(30, {0, 0, 1}), {1.0, 0.5, 0});
  const auto energy = SMF::Point_constraint_energy::all_vertices(target, g.mass());
  SMF::Quasi_rigid_prior prior;
  SMF::Flow_options options;
  options.time_step = 10.0;
  options.relative_energy_tolerance = 0;
  const SMF::Flow_result r =
      SMF::implicit_euler_flow(g, energy, prior, options, CGAL::parameters::number_of_iterations(200));
  ASSERT_TRUE(r.ok()) << SMF::to_string(r.status);
  EXPECT_LT((g.positions() - target).rowwise().norm().maxCoeff(), 1e-9 * g.bounding_box_diagonal());
}

TEST(Flows, EnergyDecreasesMonotonicallyForEveryPriorAndIntegrator) {
  const fixtures::Matrices m = shifted_sphere(3);
  fixtures::Matrices noisy = m;
  noisy.V += fixtures::random_field(m.V.rows(), 0.01, 17);
  auto run = [&](auto& prior, const char* name, bool implicit) {
    Discrete_geometry g(noisy.V, noisy.F);
    std::vector<double> energies;
    SMF::Flow_options options;
    options.time_step = implicit ? 1e-3 : 0;
    const Anchored_area_energy energy(g, 10.0);
    auto np = CGAL::parameters::number_of_iterations(15).visitor(fixtures::Energy_recorder{&energies});
    const SMF::Flow_result r = implicit ? SMF::implicit_euler_flow(g, energy, prior, options, np)
                                        : SMF::explicit_euler_flow(g, energy, prior, options, np);
    EXPECT_TRUE(r.ok()) << name << ": " << SMF::to_string(r.status);
    EXPECT_GE(energies.size(), 5u) << name;
    EXPECT_TRUE(non_increasing(r.initial_energy, energies)) << name;
    EXPECT_LT(r.final_energy, r.initial_energy) << name;
  };
  SMF::L2_prior l2;
  SMF::Quasi_rigid_prior rigid;
  SMF::Sobolev_prior<> h1(1e-3), h2(1e-3, 1e-6);
  SMF::Volume_controlled_prior volume(1e-3);
  for (bool implicit : {false, true}) {
    run(l2, "L2", implicit);
    run(rigid, "quasi-rigid", implicit);
    run(h1, "H1", implicit);
    run(h2, "H2", implicit);
  }
  run(volume, "volume-controlled", true);
}

TEST(Flows, VisitorCanStopTheFlow) {
  const fixtures::Matrices m = shifted_sphere(2);
  Discrete_geometry g(m.V, m.F);
  SMF::L2_prior prior;
  const SMF::Flow_result r = SMF::explicit_euler_flow(
      g, SMF::Area_energy(), prior, SMF::Flow_options(),
      CGAL::parameters::visitor([](const SMF::Flow_step& s) { return s.iteration < 3; }));
  EXPECT_EQ(r.status, SMF::Flow_status::stopped_by_visitor);
  EXPECT_EQ(r.iterations, 3);
}

TEST(Flows, SelfIntersectionGuardRefusesStepsThatCreateIntersections) {
  // A flat ellipsoid whose upper half is pulled far below its lower half: the unguarded flow
  // passes the sheets through each other, the guarded one stops before they touch.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  Vertex_matrix target = m.V;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) > 0.02) target(i, 2) -= 0.5;
  auto run = [&](bool guard) {
    Discrete_geometry g(m.V, m.F);
    const auto energy = SMF::Point_constraint_energy::all_vertices(target, g.mass());
    SMF::Sobolev_prior<> prior(1e-4);
    SMF::explicit_euler_flow(g, energy, prior, SMF::Flow_options(),
                             CGAL::parameters::number_of_iterations(60).do_self_intersection_tests(guard));
    fixtures::Matrices out{g.positions(), g.faces()};
    return CGAL::Polygon_mesh_processing::does_self_intersect(fixtures::to_mesh(out));
  };
  EXPECT_TRUE(run(false));
  EXPECT_FALSE(run(true));
}

// Every intersecting face pair by Polygon_mesh_processing, as sorted face index pairs.
std::vector<std::pair<int, int>> pmp_intersecting_pairs(const fixtures::Matrices& m) {
  const fixtures::Mesh mesh = fixtures::to_mesh(m);
  std::vector<std::pair<fixtures::Mesh::Face_index, fixtures::Mesh::Face_index>> found;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(found));
  std::vector<std::pair<int, int>> pairs;
  for (const auto& p : found)
    pairs.emplace_back(std::min(int(p.first), int(p.second)), std::max(int(p.first), int(p.second)));
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

TEST(Flows, SelfIntersectionGuardFindsThePairsPolygonMeshProcessingFinds) {
  // A flat ellipsoid whose upper sheet sinks through the lower one in small steps (its
  // candidate list is kept) and large ones (rebuilt), noisy so that neighbouring faces fold:
  // at every state the guard built at the start reports exactly PMP's pairs as new.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0, 0.01);
  SMF::internal::Self_intersection_guard guard(m.V, m.F);
  ASSERT_EQ(guard.initial_intersections(), 0u);
  std::size_t states_with_pairs = 0;
  fixtures::Matrices state = m;
  for (int t = 1; t <= 40; ++t) {
    const double sink = t <= 20 ? 0.002 * t : 0.04 + 0.01 * (t - 20);
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
      state.V.row(i) = m.V.row(i);
      if (m.V(i, 2) > 0.02) state.V(i, 2) -= 2 * sink;
      state.V(i, 2) += (t > 30 ? noise(random) : 0.0);
    }
    const auto expected = pmp_intersecting_pairs(state);
    EXPECT_EQ(guard.creates_new_intersection(state.V), !expected.empty()) << "state " << t;
    EXPECT_EQ(guard.new_pairs(), expected) << "state " << t;
    EXPECT_EQ(SMF::internal::Self_intersection_guard::intersecting_pairs(state.V, state.F), expected);
    states_with_pairs += !expected.empty();
  }
  EXPECT_GE(states_with_pairs, 15u);  // the sheets do pass through each other
}

TEST(Flows, SelfIntersectionGuardFindsTheFoldsOfNeighbouringFaces) {
  // A sphere under growing vertex noise: its fans fold (faces sharing a vertex or an edge
  // meet), which the guard's fan certificate must not hide. At every state it reports exactly
  // PMP's pairs, and some of them are pairs of neighbouring faces.
  const fixtures::Matrices m = fixtures::icosphere(3);
  std::mt19937 random(11);
  SMF::internal::Self_intersection_guard guard(m.V, m.F);
  ASSERT_EQ(guard.initial_intersections(), 0u);
  auto neighbours = [&](const std::pair<int, int>& p) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (m.F(p.first, a) == m.F(p.second, b)) return true;
    return false;
  };
  std::size_t neighbour_pairs = 0;
  for (int t = 1; t <= 24; ++t) {
    std::normal_distribution<double> noise(0, 0.004 * t);  // up to about half an edge length
    fixtures::Matrices state = m;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i)
      for (int k = 0; k < 3; ++k) state.V(i, k) += noise(random);
    const auto expected = pmp_intersecting_pairs(state);
    EXPECT_EQ(guard.creates_new_intersection(state.V), !expected.empty()) << "state " << t;
    EXPECT_EQ(guard.new_pairs(), expected) << "state " << t;
    neighbour_pairs += std::size_t(std::count_if(expected.begin(), expected.end(), neighbours));
  }
  EXPECT_GE(neighbour_pairs, 10u);
}

TEST(Flows, SelfIntersectionGuardFollowsAFlowOfShortenedTrials) {
  // As the explicit flow uses it: from each accepted state a full trial, then a halved one,
  // which is accepted. The candidate list renewed at the accepted state must hold for both
  // trials: each reports exactly PMP's pairs that the accepted state did not have. The upper
  // sheet of a flat ellipsoid sinks through the lower one, with noise.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0, 0.002);
  SMF::internal::Self_intersection_guard guard(m.V, m.F);
  fixtures::Matrices accepted = m, trial = m;
  std::vector<std::pair<int, int>> accepted_pairs;
  std::size_t trials_with_new_pairs = 0;
  for (int t = 0; t < 8; ++t) {
    Vertex_matrix step(m.V.rows(), 3);
    for (Eigen::Index i = 0; i < step.rows(); ++i)
      for (int k = 0; k < 3; ++k) step(i, k) = noise(random) - (k == 2 && m.V(i, 2) > 0.02 ? 0.1 : 0.0);
    for (double s : {1.0, 0.5}) {
      trial.V = accepted.V + s * step;
      std::vector<std::pair<int, int>> expected;
      const auto now = pmp_intersecting_pairs(trial);
      std::set_difference(now.begin(), now.end(), accepted_pairs.begin(), accepted_pairs.end(),
                          std::back_inserter(expected));
      EXPECT_EQ(guard.creates_new_intersection(trial.V), !expected.empty()) << "step " << t << " at " << s;
      EXPECT_EQ(guard.new_pairs(), expected) << "step " << t << " at " << s;
      trials_with_new_pairs += !expected.empty();
      if (s == 0.5) {
        guard.accept_last_checked();
        accepted = trial;
        accepted_pairs = now;
      }
    }
  }
  EXPECT_GE(trials_with_new_pairs, 10u);
}

TEST(Flows, SelfIntersectionGuardToleratesOnlyPairsTheFlowHasNotSeparated) {
  // Tolerated at the start, a pair the accepted states have separated is new again.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  fixtures::Matrices crossed = m;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) > 0.02) crossed.V(i, 2) -= 0.2;
  SMF::internal::Self_intersection_guard guard(crossed.V, crossed.F);
  ASSERT_GT(guard.initial_intersections(), 0u);
  EXPECT_FALSE(guard.creates_new_intersection(crossed.V));
  EXPECT_FALSE(guard.creates_new_intersection(m.V));
  guard.accept_last_checked();
  EXPECT_TRUE(guard.tolerated_pairs().empty());
  EXPECT_TRUE(guard.creates_new_intersection(crossed.V));
  EXPECT_EQ(guard.new_pairs(), pmp_intersecting_pairs(crossed));
}

TEST(Flows, GuardedFlowAnswersContactsLocally) {
  // The upper sheet of a flat ellipsoid is pulled down through the lower one where x > 0 (and
  // along x, tangentially) and lifted where x < 0. Guarded, the sheets only touch, and the
  // lifted half away from the pressed one still gets to its targets: a contact constrains the
  // faces about to meet, not the whole step. Sliding also lets the pressed faces follow the
  // tangential pull along the lower sheet, which holding them does not.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(2) *= 0.1;
  Vertex_matrix target = m.V;
  std::vector<Eigen::Index> lifted, pressed;
  const double pull = 0.05;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) > 0.02) {
      if (m.V(i, 0) > 0) {
        target(i, 2) -= 0.5;
        target(i, 0) += pull;
        if (m.V(i, 0) > 0.3) pressed.push_back(i);
      } else {
        target(i, 2) += 0.3;
        if (m.V(i, 0) < -0.3) lifted.push_back(i);
      }
    }
  struct Outcome { double worst_lift_error, mean_slide; };
  auto run = [&](SMF::Contact_response response) {
    Discrete_geometry g(m.V, m.F);
    const auto energy = SMF::Point_constraint_energy::all_vertices(target, g.mass());
    SMF::L2_prior prior;
    SMF::Flow_options options;
    options.relative_energy_tolerance = 0;  // the pressed half's energy dominates the change
    options.contact_response = response;
    const SMF::Flow_result r = SMF::explicit_euler_flow(
        g, energy, prior, options, CGAL::parameters::number_of_iterations(100).do_self_intersection_tests(true));
    EXPECT_TRUE(pmp_intersecting_pairs({g.positions(), g.faces()}).empty());
    EXPECT_LT(r.final_energy, r.initial_energy);
    Outcome o{0, 0};
    for (Eigen::Index i : lifted) o.worst_lift_error = std::max(o.worst_lift_error, (g.positions().row(i) - target.row(i)).norm());
    for (Eigen::Index i : pressed) o.mean_slide += (g.positions()(i, 0) - m.V(i, 0)) / double(pressed.size());
    return o;
  };
  const Outcome slide = run(SMF::Contact_response::slide), hold = run(SMF::Contact_response::hold),
                shorten = run(SMF::Contact_response::shorten_step);
  EXPECT_LT(slide.worst_lift_error, 1e-3) << "of a lift of 0.3";
  EXPECT_LT(hold.worst_lift_error, 1e-3);
  EXPECT_GT(shorten.worst_lift_error, 1e-2) << "shortening the whole step at the contact stops the lift too";
  EXPECT_GT(slide.mean_slide, 0.2 * pull) << "held " << hold.mean_slide;
  EXPECT_GT(slide.mean_slide, 2 * hold.mean_slide);
}

TEST(Fairing, SphereShrinksAtTheAnalyticMeanCurvatureFlowRate) {
  // Mean-curvature flow of a sphere: dr/dt = -2/r, so r(T)^2 = r0^2 - 4T.
  const double r0 = 1.0;
  fixtures::Mesh mesh = fixtures::to_mesh(fixtures::icosphere(4, r0));
  SMF::Fairing_options options;
  options.time_step = 1e-4;  // relative to the initial area
  const int steps = 20;
  const double area = Discrete_geometry::from_mesh(mesh).area();
  ASSERT_TRUE(SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(steps)).ok());
  const double T = steps * options.time_step * area;
  double mean_radius = 0;
  for (auto v : mesh.vertices()) mean_radius += std::sqrt((mesh.point(v) - CGAL::ORIGIN).squared_length());
  mean_radius /= num_vertices(mesh);
  EXPECT_NEAR(mean_radius, std::sqrt(r0 * r0 - 4 * T), 5e-3);
}

TEST(Fairing, AStalledFairingReturnsItsLastAcceptedState) {
  // CGAL's bull: after a few steps of 1e-4 its thin features collapse to needle triangles, and
  // no shortened step avoids a collapsed face. The mesh must still get the smoothest state
  // reached, which is the state after the accepted steps.
  const std::string path = fixtures::cgal_sample_mesh("bull.off");
  if (path.empty()) GTEST_SKIP() << "CGAL sample meshes (libcgal-demo) not installed";
  fixtures::Mesh mesh;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
  const fixtures::Mesh input = mesh;
  SMF::Fairing_options options;
  const SMF::Flow_result r = SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(10));
  ASSERT_EQ(r.status, SMF::Flow_status::stalled);
  ASSERT_GE(r.iterations, 1);
  ASSERT_LT(r.iterations, 10);
  const double area = Discrete_geometry::from_mesh(mesh).area();
  EXPECT_LT(area, Discrete_geometry::from_mesh(input).area());
  EXPECT_NEAR(area, r.final_energy, 1e-9 * area);
  // The same number of steps, asked for exactly, ends at the same state.
  fixtures::Mesh again = input;
  ASSERT_TRUE(SMF::implicit_fairing(again, options, CGAL::parameters::number_of_iterations(r.iterations)).ok());
  const auto X = Discrete_geometry::from_mesh(mesh).positions(), Y = Discrete_geometry::from_mesh(again).positions();
  EXPECT_LE((X - Y).cwiseAbs().maxCoeff(), 1e-12 * Discrete_geometry::from_mesh(input).bounding_box_diagonal());
}

// The upper half of an icosphere (faces with their centroid above z = 0.1): an open cap whose
// rim is a closed curve, plus one vertex on no face.
fixtures::Mesh spherical_cap() {
  const fixtures::Matrices sphere = fixtures::icosphere(3);
  fixtures::Matrices cap;
  cap.V = sphere.V;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f)
    if ((sphere.V.row(sphere.F(f, 0)) + sphere.V.row(sphere.F(f, 1)) + sphere.V.row(sphere.F(f, 2)))(2) > 0.3)
      kept.push_back(f);
  cap.F.resize(Eigen::Index(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) cap.F.row(Eigen::Index(k)) = sphere.F.row(kept[k]);
  fixtures::Mesh mesh = fixtures::to_mesh(cap);
  CGAL::Polygon_mesh_processing::remove_isolated_vertices(mesh);
  mesh.collect_garbage();
  mesh.add_vertex(fixtures::Point(5, 5, 5));
  return mesh;
}

TEST(Fairing, AnOpenMeshIsFairedWithItsBoundaryKept) {
  // Keeping the rim, the area flow takes the cap towards the flat disk the rim bounds: the
  // area decreases at every step and stays above the disk's, the rim and the vertex on no
  // face do not move, the interior does. With a free boundary the rim shrinks too.
  fixtures::Mesh mesh = spherical_cap();
  const fixtures::Mesh input = mesh;
  const Discrete_geometry before = Discrete_geometry::from_mesh(input);
  double rim_radius = 0, disk_area = 0;
  std::size_t rim = 0;
  for (Eigen::Index i = 0; i < before.number_of_vertices(); ++i)
    if (before.is_boundary_vertex()[std::size_t(i)]) {
      rim_radius += before.positions().row(i).head<2>().norm();
      ++rim;
    }
  ASSERT_GT(rim, 10u);
  rim_radius /= double(rim);
  disk_area = M_PI * rim_radius * rim_radius;
  SMF::Fairing_options options;
  options.time_step = 1e-2;
  double area = before.area();
  for (int step = 0; step < 5; ++step) {
    ASSERT_TRUE(SMF::implicit_fairing(mesh, options).ok());
    const double next = Discrete_geometry::from_mesh(mesh).area();
    EXPECT_LT(next, area);
    EXPECT_GT(next, 0.97 * disk_area);  // the rim's polygon bounds slightly less than the circle
    area = next;
  }
  const Vertex_matrix X0 = before.positions(), X = Discrete_geometry::from_mesh(mesh).positions();
  const Eigen::Index isolated = X0.rows() - 1;
  for (Eigen::Index i = 0; i < X0.rows(); ++i) {
    if (i == isolated || before.is_boundary_vertex()[std::size_t(i)]) {
      EXPECT_EQ(X.row(i), X0.row(i)) << "vertex " << i;
    }
  }
  EXPECT_GT((X - X0).rowwise().norm().maxCoeff(), 0.05);  // the interior flattened
  fixtures::Mesh free = input;
  options.keep_boundary = false;
  ASSERT_TRUE(SMF::implicit_fairing(free, options).ok());
  const Vertex_matrix Y = Discrete_geometry::from_mesh(free).positions();
  double rim_motion = 0;
  for (Eigen::Index i = 0; i < X0.rows(); ++i)
    if (before.is_boundary_vertex()[std::size_t(i)]) rim_motion = std::max(rim_motion, (Y.row(i) - X0.row(i)).norm());
  EXPECT_GT(rim_motion, 1e-3);
  EXPECT_EQ(Y.row(isolated), X0.row(isolated));
  // volume control needs a closed surface with every vertex on it
  fixtures::Mesh closed = fixtures::to_mesh(fixtures::icosphere(2));
  closed.add_vertex(fixtures::Point(5, 5, 5));
  options.volume_control = 1e-6;
  fixtures::expect_invalid([&] { SMF::implicit_fairing(closed, options); }, "is on no face");
}

TEST(Fairing, VolumeControlKeepsVolumeWherePlainFairingShrinks) {
  fixtures::Mesh noisy = fixtures::to_mesh(fixtures::icosphere(4));
  command_line::add_normal_noise(noisy, 0.003, 5);
  const double v0 = Discrete_geometry::from_mesh(noisy).volume();
  auto fair = [&](double lambda) {
    fixtures::Mesh m = noisy;
    SMF::Fairing_options options;
    options.volume_control = lambda;
    options.time_step = 2e-4;
    EXPECT_TRUE(SMF::implicit_fairing(m, options, CGAL::parameters::number_of_iterations(10)).ok());
    return Discrete_geometry::from_mesh(m);
  };
  Discrete_geometry plain = fair(1.0), controlled = fair(1e-6);
  EXPECT_LT(plain.volume(), 0.9 * v0);
  EXPECT_NEAR(controlled.volume(), v0, 0.01 * v0);
  // both remove the noise: the area (and so the Dirichlet energy) falls
  const double a0 = Discrete_geometry::from_mesh(noisy).area();
  EXPECT_LT(plain.area(), a0);
  EXPECT_LT(controlled.area(), a0);
}

TEST(Fairing, VolumeControlledStepsThroughTheNormalComponentsSolveTheFullSystem) {
  // The default solve (P unknowns, GMRES around the Cholesky factor of M + dt A) and the
  // explicit 3P x 3P system (Id - dt L_VP^-1 M^-1 L_d) X' = X solved by a sparse LU give the
  // same surface: the reduction is exact.
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V.col(0) *= 1.6;
  fixtures::Mesh noisy = fixtures::to_mesh(m);
  command_line::add_normal_noise(noisy, 0.01, 2);
  SMF::Fairing_options options;
  options.volume_control = 1e-6;
  options.time_step = 5e-4;
  fixtures::Mesh reduced = noisy, full = noisy;
  ASSERT_TRUE(SMF::implicit_fairing(reduced, options, CGAL::parameters::number_of_iterations(5)).ok());
  using LU = CGAL::Eigen_solver_traits<Eigen::SparseLU<SMF::Sparse_matrix, Eigen::COLAMDOrdering<int>>>;
  ASSERT_TRUE(SMF::implicit_fairing(full, options, CGAL::parameters::number_of_iterations(5).sparse_linear_solver(LU()))
                  .ok());
  const Discrete_geometry r = Discrete_geometry::from_mesh(reduced), f = Discrete_geometry::from_mesh(full),
                          before = Discrete_geometry::from_mesh(noisy);
  EXPECT_LT((r.positions() - f.positions()).cwiseAbs().maxCoeff(), 1e-9 * before.bounding_box_diagonal());
  EXPECT_GT((r.positions() - before.positions()).cwiseAbs().maxCoeff(), 1e-3 * before.bounding_box_diagonal());
  EXPECT_NEAR(r.volume(), before.volume(), 0.01 * before.volume());
  // a tolerance out of (0, 1) is refused
  options.solver_tolerance = 0;
  fixtures::expect_invalid([&] { SMF::implicit_fairing(reduced, options); }, "solver_tolerance");
}

TEST(Fairing, VolumeControlOnANoisyCgalMesh) {
  const std::string path = fixtures::cgal_sample_mesh("homer.off");
  if (path.empty()) GTEST_SKIP() << "CGAL sample meshes (libcgal-demo) not installed";
  fixtures::Mesh noisy;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, noisy));
  command_line::add_normal_noise(noisy, 0.002, 1);
  const double v0 = Discrete_geometry::from_mesh(noisy).volume();
  fixtures::Mesh plain = noisy, controlled = noisy;
  SMF::Fairing_options options;
  ASSERT_TRUE(SMF::implicit_fairing(plain, options, CGAL::parameters::number_of_iterations(10)).ok());
  options.volume_control = 1e-6;
  ASSERT_TRUE(SMF::implicit_fairing(controlled, options, CGAL::parameters::number_of_iterations(10)).ok());
  EXPECT_LT(Discrete_geometry::from_mesh(plain).volume(), 0.9 * v0);
  EXPECT_NEAR(Discrete_geometry::from_mesh(controlled).volume(), v0, 0.01 * v0);
}

TEST(Fairing, IsInvariantUnderRigidMotionAndScaling) {
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V += fixtures::random_field(m.V.rows(), 0.01, 2);
  const Eigen::Matrix3d R = fixtures::rotation(70, {0.2, 1, 0.4});
  const Eigen::RowVector3d t(3, -2, 5);
  for (double lambda : {1.0, 1e-6}) {
    SMF::Fairing_options options;
    options.volume_control = lambda;
    auto fair = [&](const Vertex_matrix& V) {
      fixtures::Mesh mesh = fixtures::to_mesh({V, m.F});
      EXPECT_TRUE(SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(3)).ok());
      return Discrete_geometry::from_mesh(mesh).positions();
    };
    const Vertex_matrix reference = fair(m.V);
    const Vertex_matrix moved = fair(fixtures::rigidly_moved(m.V, R, t));
    EXPECT_LT((moved - fixtures::rigidly_moved(reference, R, t)).norm(), 1e-9 * reference.norm());
    for (double s : {1e-8, 1e8})
      EXPECT_LT((fair(s * m.V) / s - reference).norm(), 1e-9 * reference.norm()) << s;
  }
}

TEST(Fairing, HigherOrderFormSmoothsLessAggressivelyThanH1AtTheSameStep) {
  fixtures::Mesh noisy = fixtures::to_mesh(fixtures::icosphere(3));
  command_line::add_normal_noise(noisy, 0.005, 8);
  const double a0 = Discrete_geometry::from_mesh(noisy).area();
  fixtures::Mesh h1 = noisy, h2 = noisy;
  SMF::Fairing_options options;
  ASSERT_TRUE(SMF::implicit_fairing(h1, options, CGAL::parameters::number_of_iterations(5)).ok());
  options.higher_order = 1e-6;
  ASSERT_TRUE(SMF::implicit_fairing(h2, options, CGAL::parameters::number_of_iterations(5)).ok());
  const double a1 = Discrete_geometry::from_mesh(h1).area(), a2 = Discrete_geometry::from_mesh(h2).area();
  EXPECT_LT(a1, a0);
  EXPECT_LT(a2, a0);
  EXPECT_GT(a2, a1);  // the extra term penalizes (damps) the high-frequency velocities
}

TEST(Fairing, WorksOnPolyhedronLikeOnSurfaceMesh) {
  fixtures::Matrices m = fixtures::icosphere(2);
  m.V += fixtures::random_field(m.V.rows(), 0.01, 4);
  fixtures::Mesh sm = fixtures::to_mesh(m);
  fixtures::Polyhedron poly = fixtures::to_mesh<fixtures::Polyhedron>(m);
  SMF::Fairing_options options;
  options.volume_control = 1e-6;
  ASSERT_TRUE(SMF::implicit_fairing(sm, options, CGAL::parameters::number_of_iterations(2)).ok());
  ASSERT_TRUE(SMF::implicit_fairing(poly, options, CGAL::parameters::number_of_iterations(2)).ok());
  EXPECT_NEAR(Discrete_geometry::from_mesh(sm).volume(), Discrete_geometry::from_mesh(poly).volume(), 1e-12);
}

TEST(BadInput, FairingRejectsOpenMeshesForVolumeControlAndBadOptions) {
  fixtures::Mesh open;
  auto p = open.add_vertex({0, 0, 0}), q = open.add_vertex({1, 0, 0}), r = open.add_vertex({0, 1, 0});
  open.add_face(p, q, r);
  SMF::Fairing_options options;
  options.volume_control = 1e-6;
  EXPECT_THROW(SMF::implicit_fairing(open, options), SMF::Invalid_input);
  fixtures::Mesh sphere = fixtures::to_mesh(fixtures::icosphere(1));
  const fixtures::Mesh before = sphere;
  for (auto bad : {SMF::Fairing_options{-1.0}, SMF::Fairing_options{1e-4, 0.0},
                   SMF::Fairing_options{1e-4, 2.0}, SMF::Fairing_options{1e-4, 0.5, 1e-6}}) {
    EXPECT_THROW(SMF::implicit_fairing(sphere, bad), SMF::Invalid_input);
  }
  for (auto v : sphere.vertices()) EXPECT_EQ(sphere.point(v), before.point(v));  // untouched
}

TEST(Flows, ACollapsingFlowIsReportedNotSilentlyAccepted) {
  // Long implicit fairing of a sphere shrinks it towards a point: the faces would collapse.
  // Steps that make any face smaller than 1e-12 of the initial mean area are refused, so the
  // flow ends `stalled`, and implicit_fairing hands back the last accepted state: shrunk, but
  // with no collapsed face.
  fixtures::Mesh mesh = fixtures::to_mesh(fixtures::icosphere(2));
  const fixtures::Mesh before = mesh;
  SMF::Fairing_options options;
  options.time_step = 1.0;
  const SMF::Flow_result r = SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(200));
  EXPECT_EQ(r.status, SMF::Flow_status::stalled) << SMF::to_string(r.status) << " after " << r.iterations;
  EXPECT_FALSE(r.ok());
  EXPECT_LT(r.iterations, 200);
  const Discrete_geometry input = Discrete_geometry::from_mesh(before), output = Discrete_geometry::from_mesh(mesh);
  EXPECT_LT(output.area(), 1e-6 * input.area());
  const Eigen::VectorXd areas0 = SMF::internal::double_face_areas(input.positions(), input.faces());
  const Eigen::VectorXd areas = SMF::internal::double_face_areas(output.positions(), output.faces());
  EXPECT_GE(areas.minCoeff(), 1e-12 * areas0.mean());
}
