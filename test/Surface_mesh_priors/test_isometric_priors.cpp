// The isometric priors: the quasi-isometric prior's lagged factorization and rigid
// amplification, and the volumetric isometric prior on a TetGen interior.
#include <CGAL/Surface_mesh_flows/Point_constraint_energy.h>
#include <CGAL/Surface_mesh_flows/Quasi_isometric_prior.h>
#include <CGAL/Surface_mesh_flows/Rigid_motion_projections.h>
#include <CGAL/Surface_mesh_flows/Volumetric_isometric_prior.h>
#include <CGAL/Surface_mesh_flows/explicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>

#include "expect_invalid.h"
#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace SMF = CGAL::Surface_mesh_flows;
using SMF::Discrete_geometry;
using SMF::Vertex_matrix;

namespace {

// An ellipsoid elongated along x (semi-axes 3, 1, 0.8), off the origin, slightly perturbed.
Discrete_geometry limb(int levels) {
  const fixtures::Matrices m = fixtures::deformed_icosphere(levels, {3.0, 1.0, 0.8}, 0.005, 31, {1, 2, -1});
  return Discrete_geometry(m.V, m.F);
}

using fixtures::expect_invalid;

// apply(apply_inverse(d)) = d, the inverse symmetric and positive, apply symmetric.
template <class Prior>
void expect_spd(const Discrete_geometry& g, Prior& prior, const char* name) {
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 21);
  const Vertex_matrix e = fixtures::random_field(g.number_of_vertices(), 1.0, 22);
  prior.update(g);
  Vertex_matrix v, back, w, Md, Me;
  prior.apply_inverse(g, d, v);
  prior.apply(g, v, back);
  EXPECT_LT(fixtures::relative_error(back, d), 1e-9) << name;
  prior.apply_inverse(g, e, w);
  EXPECT_NEAR(v.cwiseProduct(e).sum(), d.cwiseProduct(w).sum(), 1e-9 * v.norm() * e.norm()) << name;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Vertex_matrix r = fixtures::random_field(g.number_of_vertices(), 1.0, seed);
    Vertex_matrix Gr;
    prior.apply_inverse(g, r, Gr);
    EXPECT_GT(Gr.cwiseProduct(r).sum(), 0) << name;
  }
  prior.apply(g, d, Md);
  prior.apply(g, e, Me);
  EXPECT_NEAR(Md.cwiseProduct(e).sum(), d.cwiseProduct(Me).sum(), 1e-10 * Md.norm() * e.norm()) << name;
}

// Target: the vertices beyond x = 2.2 (the ellipsoid's right end) bent by 40 degrees about z
// through (2.2, 2, -1).
Vertex_matrix bent(const Vertex_matrix& X, std::vector<int>* moved = nullptr) {
  Vertex_matrix Y = X;
  const Eigen::RowVector3d c(2.2, 2, -1);
  const Eigen::Matrix3d R = fixtures::rotation(40, {0, 0, 1});
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if (X(i, 0) > c(0)) {
      Y.row(i) = (X.row(i) - c) * R.transpose() + c;
      if (moved) moved->push_back(int(i));
    }
  return Y;
}

template <class Prior>
SMF::Flow_result flow(Discrete_geometry& g, const SMF::Point_constraint_energy& energy, Prior& prior, int steps) {
  SMF::Flow_options options;
  options.relative_energy_tolerance = 0;
  return SMF::explicit_euler_flow(g, energy, prior, options, CGAL::parameters::number_of_iterations(steps));
}

}  // namespace

// ---------------------------------------------------------------- quasi-isometric, part 2

TEST(QuasiIsometricPrior, RigidMotionsAreAmplifiedExactlyAndTheRestIsTheTextsOperator) {
  Discrete_geometry g = limb(3);
  SMF::Quasi_isometric_options o;
  o.rigid_penalty = 2e-3;
  SMF::Quasi_isometric_prior<> amplified(o);
  o.rigid_penalty = 1;
  SMF::Quasi_isometric_prior<> text(o);
  expect_spd(g, amplified, "quasi-isometric, rigid penalty 2e-3");
  expect_spd(g, text, "quasi-isometric, rigid penalty 1");
  const SMF::Rigid_motion_projections P(g.positions(), g.mass());
  const Vertex_matrix rigid = P.rotation_field({0.3, -1, 0.4}) + P.translation_field({1, 2, 3});
  Vertex_matrix v, w;
  amplified.apply_inverse(g, g.mass().asDiagonal() * rigid, v);
  text.apply_inverse(g, g.mass().asDiagonal() * rigid, w);
  EXPECT_LT(fixtures::relative_error(v, rigid / 2e-3), 1e-9);  // exact factor 1/lR
  EXPECT_LT(fixtures::relative_error(w, rigid), 1e-9);        // the edge term ignores rigid motions
  // On a differential with no rigid component both agree.
  const Vertex_matrix r = fixtures::random_field(g.number_of_vertices(), 1.0, 5);
  const Vertex_matrix n = g.mass().asDiagonal() * (g.mass().cwiseInverse().asDiagonal() * r - P.rigid(g.mass().cwiseInverse().asDiagonal() * r));
  amplified.apply_inverse(g, n, v);
  text.apply_inverse(g, n, w);
  EXPECT_LT(fixtures::relative_error(v, w), 1e-9);
}

TEST(QuasiIsometricPrior, TheEdgeTermOfTheAreaScaleIgnoresRigidMotionsAndIsResolutionIndependent) {
  // relative_to_area: the edge term of the same smooth stretching field is about the same on a
  // coarse and on a fine mesh of the same shape; per_edge (the text's) falls with the edge length.
  auto ratio = [](int levels, SMF::Isometric_scale scale) {
    Discrete_geometry g = limb(levels);
    SMF::Quasi_isometric_options o;
    o.scale = scale;
    SMF::Quasi_isometric_prior<> prior(o);
    const SMF::Sparse_matrix ML = prior.interleaved_metric_matrix(g);
    auto form = [&](const Vertex_matrix& v) {
      const Eigen::Map<const SMF::Vector> x(v.data(), v.size());
      return x.dot(ML * x) - fixtures::mass_inner(g, v, v);
    };
    const SMF::Rigid_motion_projections P(g.positions(), g.mass());
    const Vertex_matrix rigid = P.rotation_field({0.3, -1, 0.4}) + P.translation_field({1, 2, 3});
    EXPECT_LT(std::abs(form(rigid)), 1e-11 * fixtures::mass_inner(g, rigid, rigid));
    Vertex_matrix stretch = Vertex_matrix::Zero(g.number_of_vertices(), 3);
    stretch.col(0) = g.positions().col(0).array().square();  // smooth, non-uniform stretching along x
    return form(stretch) / fixtures::mass_inner(g, stretch, stretch);
  };
  const double area_coarse = ratio(2, SMF::Isometric_scale::relative_to_area);
  const double area_fine = ratio(4, SMF::Isometric_scale::relative_to_area);
  const double edge_coarse = ratio(2, SMF::Isometric_scale::per_edge);
  const double edge_fine = ratio(4, SMF::Isometric_scale::per_edge);
  EXPECT_NEAR(area_fine / area_coarse, 1.0, 0.3);
  EXPECT_LT(edge_fine / edge_coarse, 0.15);  // 16 times more faces: about 1/16
}

TEST(QuasiIsometricPrior, ALaggedFactorizationGivesTheSameFlowAndFollowsRigidMotionsExactly) {
  const Discrete_geometry rest = limb(3);
  const Vertex_matrix target = bent(rest.positions());
  const SMF::Point_constraint_energy energy = SMF::Point_constraint_energy::all_vertices(
      target, SMF::Vector::Constant(target.rows(), 1.0 / double(target.rows())));
  SMF::Quasi_isometric_options every, lagged;
  every.refactor_tolerance = 0;
  lagged.refactor_tolerance = 0.05;
  SMF::Quasi_isometric_prior<> fresh(every), lag(lagged);
  Discrete_geometry a = rest, b = rest;
  const SMF::Flow_result ra = flow(a, energy, fresh, 40), rb = flow(b, energy, lag, 40);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_LT(rb.final_energy, 0.6 * rb.initial_energy);
  EXPECT_NEAR(rb.final_energy, ra.final_energy, 0.05 * ra.final_energy);
  EXPECT_LT((a.positions() - b.positions()).norm(), 0.02 * (rest.positions() - a.positions()).norm());
  EXPECT_EQ(fresh.factorizations(), ra.iterations);
  EXPECT_LT(lag.factorizations(), ra.iterations / 2);
  // A rigid motion alone never refactors, and the rotated factorization is the fresh one.
  SMF::Quasi_isometric_prior<> follower(lagged), reference(every);
  Discrete_geometry g = rest;
  follower.update(g);
  g.set_positions(fixtures::rigidly_moved(rest.positions(), fixtures::rotation(70, {1, 2, 0.5}), {3, -1, 2}));
  follower.update(g);
  reference.update(g);
  EXPECT_EQ(follower.factorizations(), 1);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 8);
  Vertex_matrix v, w;
  follower.apply_inverse(g, d, v);
  reference.apply_inverse(g, d, w);
  EXPECT_LT(fixtures::relative_error(v, w), 1e-9);
}

TEST(QuasiIsometricPrior, ThePcgSolverGivesTheDirectSolversVelocity) {
  Discrete_geometry g = limb(3);
  SMF::Quasi_isometric_prior<> direct;
  SMF::Quasi_isometric_prior<SMF::internal::Quasi_isometric_solver> pcg;
  expect_spd(g, pcg, "quasi-isometric, PCG");
  direct.update(g);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 8);
  Vertex_matrix v, w;
  direct.apply_inverse(g, d, v);
  pcg.apply_inverse(g, d, w);
  EXPECT_LT(fixtures::relative_error(v, w), 1e-8);
}

// ---------------------------------------------------------------- volumetric

TEST(VolumetricIsometricPrior, IsSymmetricPositiveDefiniteWithZeroGradientOnTheInterior) {
  Discrete_geometry g = limb(3);
  SMF::Volumetric_isometric_prior prior(g);
  ASSERT_GT(prior.number_of_interior_vertices(), 0);
  EXPECT_TRUE(prior.positions().topRows(g.number_of_vertices()) == g.positions());
  expect_spd(g, prior, "volumetric");
  // The full velocity: ML [v_S; v_I] = [dE; 0], the interior moves, and v_S is the surface velocity
  // (rigid penalty 1: nothing added).
  SMF::Volumetric_isometric_options o;
  o.rigid_penalty = 1;
  SMF::Volumetric_isometric_prior plain(g, o);
  plain.update(g);
  const Vertex_matrix dE = fixtures::random_field(g.number_of_vertices(), 1.0, 3);
  const Vertex_matrix V = plain.full_velocity(dE);
  const Vertex_matrix back = plain.full_metric_times(V);
  const Eigen::Index P = g.number_of_vertices(), I = plain.number_of_interior_vertices();
  EXPECT_LT(back.bottomRows(I).norm(), 1e-10 * dE.norm());
  EXPECT_LT(fixtures::relative_error(Vertex_matrix(back.topRows(P)), dE), 1e-10);
  EXPECT_GT(V.bottomRows(I).norm(), 1e-3 * V.topRows(P).norm() * std::sqrt(double(I) / double(P)));
  Vertex_matrix v;
  plain.apply_inverse(g, dE, v);
  EXPECT_LT(fixtures::relative_error(v, Vertex_matrix(V.topRows(P))), 1e-12);
}

TEST(VolumetricIsometricPrior, RigidMotionsOfSurfaceAndInteriorAreInTheEdgeTermsNullSpace) {
  Discrete_geometry g = limb(2);
  SMF::Volumetric_isometric_options soft, stiff;
  soft.rigid_penalty = stiff.rigid_penalty = 1;
  stiff.stiffness = 10 * soft.stiffness;
  SMF::Volumetric_isometric_prior a(g, soft), b(g, stiff);
  a.update(g);
  b.update(g);
  const Vertex_matrix X = a.positions();
  const SMF::Rigid_motion_projections P(X, SMF::Vector::Ones(X.rows()));
  const Vertex_matrix rigid = P.rotation_field({0.3, -1, 0.4}) + P.translation_field({1, 2, 3});
  const Vertex_matrix stretch = P.scaling_field(1.0);
  auto form = [](const SMF::Volumetric_isometric_prior& p, const Vertex_matrix& v) {
    return p.full_metric_times(v).cwiseProduct(v).sum();
  };
  // Only the edge term depends on the stiffness: it is zero on the rigid field.
  EXPECT_LT(std::abs(form(b, rigid) - form(a, rigid)), 1e-10 * form(a, rigid));
  EXPECT_GT(form(b, stretch) - form(a, stretch), 0.3 * form(a, stretch));
  // The carried interior follows a rigid motion of the surface exactly.
  const Eigen::Matrix3d R = fixtures::rotation(50, {1, 1, 0});
  Discrete_geometry moved(fixtures::rigidly_moved(g.positions(), R, {1, -2, 0.5}), g.faces());
  a.update(moved);
  EXPECT_LT((a.positions() - fixtures::rigidly_moved(X, R, {1, -2, 0.5})).norm(), 1e-9 * X.norm());
  EXPECT_EQ(a.factorizations(), 1);  // and reuses its factorization, rotated
}

TEST(VolumetricIsometricPrior, KeepsDistancesThroughTheVolumeBetterThanTheSurfacePrior) {
  // Bending one end of the limb, the other held: the tetrahedron edges joining two surface
  // vertices through the interior keep their lengths better under the volumetric prior than
  // under the surface one.
  const Discrete_geometry rest = limb(3);
  std::vector<int> moved;
  const Vertex_matrix target = bent(rest.positions(), &moved);
  std::vector<SMF::Point_constraint_energy::Constraint> c;
  for (int i : moved) c.push_back({i, target.row(i), 1.0 / double(moved.size())});
  for (Eigen::Index i = 0; i < rest.number_of_vertices(); ++i)  // the other end held in place
    if (rest.positions()(i, 0) < -0.2) c.push_back({int(i), rest.positions().row(i), 1.0 / double(moved.size())});
  const SMF::Point_constraint_energy energy(c);
  SMF::Volumetric_isometric_prior volumetric(rest);
  SMF::Quasi_isometric_prior<> surface;
  // Both flows stop at the same fit: the energy down to 30% of its initial value.
  const double initial = energy.value(rest);
  auto until_fit = [&](const SMF::Flow_step& s) { return s.energy > 0.3 * initial; };
  Discrete_geometry a = rest, b = rest;
  SMF::Flow_options options;
  options.relative_energy_tolerance = 0;
  auto np = CGAL::parameters::number_of_iterations(400).visitor(until_fit);
  const SMF::Flow_result ra = SMF::explicit_euler_flow(a, energy, volumetric, options, np);
  const SMF::Flow_result rb = SMF::explicit_euler_flow(b, energy, surface, options, np);
  ASSERT_EQ(ra.status, SMF::Flow_status::stopped_by_visitor);
  ASSERT_EQ(rb.status, SMF::Flow_status::stopped_by_visitor);
  std::set<std::pair<int, int>> surface_edges(rest.edges().begin(), rest.edges().end());
  const Eigen::Index P = rest.number_of_vertices();
  auto change = [&](const Vertex_matrix& X) {
    double sum = 0;
    int n = 0;
    for (const auto& [i, j] : volumetric.edges()) {
      if (i >= P || j >= P || surface_edges.count({i, j}) || surface_edges.count({j, i})) continue;
      const double l0 = (rest.positions().row(i) - rest.positions().row(j)).norm();
      sum += std::pow((X.row(i) - X.row(j)).norm() / l0 - 1, 2);
      ++n;
    }
    EXPECT_GT(n, 100);
    return std::sqrt(sum / n);
  };
  EXPECT_LT(change(a.positions()), 0.95 * change(b.positions()))  // measured 0.91
      << change(a.positions()) << " vs " << change(b.positions());
}

TEST(VolumetricIsometricPrior, RefusesOpenAndSelfIntersectingTemplatesClearly) {
  const Discrete_geometry g = limb(2);
  SMF::Face_matrix open = g.faces().topRows(g.faces().rows() - 1);
  expect_invalid([&] { SMF::Volumetric_isometric_prior p(Discrete_geometry(g.positions(), open)); }, "not closed");
  expect_invalid([&] { SMF::Volumetric_isometric_prior p(Discrete_geometry(g.positions(), open)); }, "surface prior");
  // Two overlapping copies of the ellipsoid as one mesh: closed, but intersecting itself.
  Vertex_matrix V(2 * g.number_of_vertices(), 3);
  V << g.positions(), g.positions().rowwise() + Eigen::RowVector3d(0.5, 0.3, 0.1);
  SMF::Face_matrix F(2 * g.faces().rows(), 3);
  F << g.faces(), g.faces().array() + int(g.number_of_vertices());
  expect_invalid([&] { SMF::Volumetric_isometric_prior p(Discrete_geometry(V, F)); }, "intersects itself");
  SMF::Volumetric_isometric_options bad;
  bad.tetrahedron_quality = 0.5;
  expect_invalid([&] { SMF::Volumetric_isometric_prior p(g, bad); }, "quality");
}
