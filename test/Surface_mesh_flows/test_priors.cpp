// Layer 2 priors: the algebra of the inner products (projections, inverses, smoothness).
#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Volume_controlled_prior.h>

#include "test_fixtures.h"

#include <gtest/gtest.h>

namespace SMF = CGAL::Surface_mesh_flows;
using SMF::Discrete_geometry;
using SMF::Vertex_matrix;

namespace {

// An irregular closed mesh: a perturbed, anisotropically scaled icosphere off the origin.
Discrete_geometry irregular_geometry(int levels = 3) {
  const fixtures::Matrices m = fixtures::deformed_icosphere(levels, {2.0, 1.0, 0.7}, 0.02, 11, {3, -1, 2});
  return Discrete_geometry(m.V, m.F);
}

}  // namespace

TEST(RigidProjections, AreIdempotentAndMutuallyMassOrthogonal) {
  Discrete_geometry g = irregular_geometry();
  SMF::Rigid_motion_projections P(g.positions(), g.mass());
  const Vertex_matrix v = fixtures::random_field(g.number_of_vertices(), 1.0, 5);
  const Vertex_matrix T = P.translation(v), R = P.rotation(v), S = P.scaling(v);
  EXPECT_LT(fixtures::relative_error(P.translation(T), T), 1e-12);
  EXPECT_LT(fixtures::relative_error(P.rotation(R), R), 1e-12);
  EXPECT_LT(fixtures::relative_error(P.scaling(S), S), 1e-12);
  const double scale = fixtures::mass_inner(g, v, v);
  EXPECT_LT(std::abs(fixtures::mass_inner(g, T, R)), 1e-12 * scale);
  EXPECT_LT(std::abs(fixtures::mass_inner(g, T, S)), 1e-12 * scale);
  EXPECT_LT(std::abs(fixtures::mass_inner(g, R, S)), 1e-12 * scale);
  // Orthogonal projections: the residual is M-orthogonal to each range.
  const Vertex_matrix N = v - T - R - S;
  EXPECT_LT(std::abs(fixtures::mass_inner(g, N, T)), 1e-12 * scale);
  EXPECT_LT(std::abs(fixtures::mass_inner(g, N, R)), 1e-12 * scale);
  EXPECT_LT(std::abs(fixtures::mass_inner(g, N, S)), 1e-12 * scale);
  // Each projection annihilates the other two ranges.
  EXPECT_LT(P.rotation(T).norm(), 1e-10 * T.norm());
  EXPECT_LT(P.translation(R).norm(), 1e-10 * R.norm());
  EXPECT_LT(P.rotation(S).norm(), 1e-10 * S.norm());
}

TEST(QuasiRigidPrior, ScalesEachRigidComponentByExactlyOneOverItsPenalty) {
  Discrete_geometry g = irregular_geometry();
  SMF::Quasi_rigid_penalties penalties{2e-3, 5e-4, 1e-2};
  SMF::Quasi_rigid_prior prior(penalties);
  prior.update(g);
  const auto& P = prior.projections();
  const Vertex_matrix translation = P.translation_field({0.3, -0.2, 0.9});
  const Vertex_matrix rotation = P.rotation_field({0.1, 0.5, -0.4});
  const Vertex_matrix scaling = P.scaling_field(0.7);
  const Vertex_matrix v = fixtures::random_field(g.number_of_vertices(), 1.0, 9);
  const Vertex_matrix non_rigid = v - P.translation(v) - P.rotation(v) - P.scaling(v);
  auto velocity_of = [&](const Vertex_matrix& field) {  // L^-1 applied to an L2 gradient field
    Vertex_matrix out;
    prior.apply_inverse(g, g.mass().asDiagonal() * field, out);
    return out;
  };
  EXPECT_LT(fixtures::relative_error(velocity_of(translation), translation / penalties.translation), 1e-12);
  EXPECT_LT(fixtures::relative_error(velocity_of(rotation), rotation / penalties.rotation), 1e-12);
  EXPECT_LT(fixtures::relative_error(velocity_of(scaling), scaling / penalties.scaling), 1e-12);
  EXPECT_LT(fixtures::relative_error(velocity_of(non_rigid), non_rigid), 1e-12);
}

TEST(Priors, ApplyAndApplyInverseAreMutuallyInverseAndTheMetricIsSymmetricPositive) {
  Discrete_geometry g = irregular_geometry();
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 21);
  const Vertex_matrix e = fixtures::random_field(g.number_of_vertices(), 1.0, 22);
  auto check = [&](auto& prior, const char* name) {
    prior.update(g);
    Vertex_matrix v, back, w;
    prior.apply_inverse(g, d, v);
    prior.apply(g, v, back);
    EXPECT_LT(fixtures::relative_error(back, d), 1e-9) << name;
    // <(ML)^-1 d, e> = <d, (ML)^-1 e>: the inverse of a symmetric operator is symmetric
    prior.apply_inverse(g, e, w);
    EXPECT_NEAR(v.cwiseProduct(e).sum(), d.cwiseProduct(w).sum(), 1e-9 * v.norm() * e.norm()) << name;
    EXPECT_GT(v.cwiseProduct(d).sum(), 0) << name;
  };
  SMF::L2_prior l2;
  SMF::Quasi_rigid_prior rigid;
  SMF::Sobolev_prior<> h1(1e-2);
  SMF::Sobolev_prior<> h2(1e-2, 1e-4);
  check(l2, "L2");
  check(rigid, "quasi-rigid");
  check(h1, "H1");
  check(h2, "H2");
}

TEST(SobolevPrior, VelocitiesAreSmootherThanTheL2GradientOnANoisyField) {
  Discrete_geometry g = irregular_geometry(4);
  const Vertex_matrix noisy_differential =
      g.mass().asDiagonal() * fixtures::random_field(g.number_of_vertices(), 1.0, 3);
  auto normalized_dirichlet = [&](const Vertex_matrix& v) {  // -tr(v^T L v) / |v|_M^2
    return -(v.transpose() * (g.cotangent_laplacian() * v)).trace() / fixtures::mass_inner(g, v, v);
  };
  SMF::L2_prior l2;
  Vertex_matrix v_l2, v_h1, v_h2;
  l2.apply_inverse(g, noisy_differential, v_l2);
  SMF::Sobolev_prior<> h1(1e-3);
  h1.update(g);
  h1.apply_inverse(g, noisy_differential, v_h1);
  SMF::Sobolev_prior<> h2(1e-3, 1e-6);
  h2.update(g);
  h2.apply_inverse(g, noisy_differential, v_h2);
  EXPECT_LT(normalized_dirichlet(v_h1), 0.2 * normalized_dirichlet(v_l2));
  EXPECT_LT(normalized_dirichlet(v_h2), normalized_dirichlet(v_h1));
}

TEST(SobolevPrior, KeepsItsFactoredMetricWithinTheRefactorizationTolerance) {
  // A small move changes ML by less than the tolerance: the velocities stay those of the
  // factored state (and apply() its matrix, so ML ML^-1 = Id holds); a large one refactors.
  Discrete_geometry g = irregular_geometry(2);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 5);
  SMF::Sobolev_prior<> exact(1e-2), lagged(1e-2);
  lagged.set_refactorization_tolerance(0.05);
  EXPECT_THROW(lagged.set_refactorization_tolerance(-1), SMF::Invalid_input);
  exact.update(g);
  lagged.update(g);
  Vertex_matrix at_start, v, w, back;
  exact.apply_inverse(g, d, at_start);
  auto moved = [&](double amplitude) {
    return Discrete_geometry(g.positions() + fixtures::random_field(g.number_of_vertices(), amplitude, 6), g.faces());
  };
  const Discrete_geometry near = moved(1e-4), far = moved(0.2);
  ASSERT_LT((exact.metric_matrix(near) - exact.metric_matrix(g)).norm(), 0.05 * exact.metric_matrix(g).norm());
  ASSERT_GT((exact.metric_matrix(far) - exact.metric_matrix(g)).norm(), 0.05 * exact.metric_matrix(g).norm());
  lagged.update(near);
  lagged.apply_inverse(near, d, v);
  EXPECT_LT(fixtures::relative_error(v, at_start), 1e-12);
  lagged.apply(near, v, back);
  EXPECT_LT(fixtures::relative_error(back, d), 1e-8);
  exact.update(near);
  exact.apply_inverse(near, d, w);
  EXPECT_GT(fixtures::relative_error(w, at_start), 0);  // the exact prior did move
  lagged.update(far);
  exact.update(far);
  lagged.apply_inverse(far, d, v);
  exact.apply_inverse(far, d, w);
  EXPECT_LT(fixtures::relative_error(v, w), 1e-12);
}

TEST(SobolevPrior, IsScaleInvariantWhenRelativeToArea) {
  // Velocities in the relative scale: G(sX, s^2 d) = G(X, d) since ML scales as s^2.
  Discrete_geometry g = irregular_geometry(2);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 4);
  SMF::Sobolev_prior<> prior(1e-2, 1e-4);
  prior.update(g);
  Vertex_matrix reference;
  prior.apply_inverse(g, d, reference);
  for (double s : {1e-8, 1e8}) {
    Discrete_geometry scaled(s * g.positions(), g.faces());
    prior.update(scaled);
    Vertex_matrix v;
    prior.apply_inverse(scaled, s * s * d, v);
    EXPECT_LT(fixtures::relative_error(v, reference), 1e-8) << s;
  }
}

TEST(VolumeControlledPrior, RemovesLocalVolumeChangeAndKeepsTangentialMotion) {
  fixtures::Matrices m = fixtures::icosphere(4, 1.3);
  Discrete_geometry g(m.V, m.F);
  SMF::Volume_controlled_prior prior(1e-6);
  prior.update(g);
  const Vertex_matrix& N = g.vertex_normals();
  auto volume_rate = [&](const Vertex_matrix& v) {  // sum_i v_i . M_ii n_i
    return (g.mass().asDiagonal() * N).cwiseProduct(v).sum();
  };
  // A smooth inflating field loses (almost) all of its volume change.
  Vertex_matrix inflate(g.number_of_vertices(), 3);
  for (Eigen::Index i = 0; i < inflate.rows(); ++i)
    inflate.row(i) = (1.0 + 0.5 * g.positions()(i, 2)) * N.row(i);
  const Vertex_matrix projected = prior.volume_preserving_part(g, inflate);
  EXPECT_LT(std::abs(volume_rate(projected)), 0.02 * std::abs(volume_rate(inflate)));
  // A tangential field passes unchanged.
  Vertex_matrix tangential(g.number_of_vertices(), 3);
  for (Eigen::Index i = 0; i < tangential.rows(); ++i)
    tangential.row(i) = N.row(i).cross(Eigen::RowVector3d(0.3, 1.0, -0.2));
  EXPECT_LT(fixtures::relative_error(prior.volume_preserving_part(g, tangential), tangential), 1e-12);
  // The local volume change of each one-ring is removed too, not just the global one.
  double worst_local = 0, typical_local = 0;
  const auto& rings = g.one_rings();
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    double before = g.mass()(i) * N.row(i).dot(inflate.row(i)),
           after = g.mass()(i) * N.row(i).dot(projected.row(i));
    for (int j : rings[i]) {
      before += g.mass()(j) * N.row(j).dot(inflate.row(j));
      after += g.mass()(j) * N.row(j).dot(projected.row(j));
    }
    worst_local = std::max(worst_local, std::abs(after));
    typical_local += std::abs(before) / g.number_of_vertices();
  }
  EXPECT_LT(worst_local, 0.1 * typical_local);
}

TEST(VolumeControlledPrior, InverseMatrixMatchesApplyInverseAndLambdaOneIsL2) {
  Discrete_geometry g = irregular_geometry(2);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 8);
  for (double lambda : {1e-6, 0.3, 1.0}) {
    SMF::Volume_controlled_prior prior(lambda);
    prior.update(g);
    Vertex_matrix v;
    prior.apply_inverse(g, d, v);
    Eigen::Map<const Eigen::VectorXd> flat(d.data(), d.size());
    Eigen::VectorXd via_matrix = prior.inverse_matrix(g) * flat;
    EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()) - via_matrix).norm(), 1e-12 * v.norm());
    if (lambda == 1.0) {
      SMF::L2_prior l2;
      Vertex_matrix w;
      l2.apply_inverse(g, d, w);
      EXPECT_LT(fixtures::relative_error(v, w), 1e-14);
    }
  }
  EXPECT_THROW(SMF::Volume_controlled_prior(0.0), SMF::Invalid_input);
  EXPECT_THROW(SMF::Volume_controlled_prior(1.5), SMF::Invalid_input);
}
