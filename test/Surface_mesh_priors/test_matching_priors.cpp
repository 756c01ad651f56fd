// The priors for shape matching: part segmentation, quasi-articulated, quasi-isometric and
// rigid + H1 (properties of the inner products, flows with them, and bad input).
#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Part_segmentation.h>
#include <CGAL/Surface_mesh_flows/Point_constraint_energy.h>
#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_isometric_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Rigid_sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/explicit_euler_flow.h>
#include <CGAL/Surface_mesh_flows/implicit_euler_flow.h>

#include "expect_invalid.h"
#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace SMF = CGAL::Surface_mesh_flows;
using SMF::Discrete_geometry;
using SMF::Part_segmentation;
using SMF::Vertex_matrix;

namespace {

// An ellipsoid elongated along x (semi-axes 3, 1, 0.8), off the origin, slightly perturbed.
Discrete_geometry limb_geometry(int levels = 4) {
  const fixtures::Matrices m = fixtures::deformed_icosphere(levels, {3.0, 1.0, 0.8}, 0.005, 31, {1, 2, -1});
  return Discrete_geometry(m.V, m.F);
}

// Labels by slabs along x (relative to the ellipsoid's centre x = 1): each cut value starts a
// new label, so {-1.2, 1.2} gives three parts 10 | 20 | 30 with the middle one largest.
std::vector<int> slab_labels(const Discrete_geometry& g, const std::vector<double>& cuts) {
  std::vector<int> labels(static_cast<std::size_t>(g.number_of_vertices()));
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    int label = 10;
    for (double c : cuts)
      if (g.positions()(i, 0) - 1 > c) label += 10;
    labels[i] = label;
  }
  return labels;
}

SMF::Part_segmentation_options band(double width) {
  SMF::Part_segmentation_options o;
  o.band_width = width;
  return o;
}

template <class Prior>
Vertex_matrix velocity_of(const Discrete_geometry& g, const Prior& prior, const Vertex_matrix& field) {
  Vertex_matrix out;  // L^-1 applied to an L2 gradient field
  prior.apply_inverse(g, g.mass().asDiagonal() * field, out);
  return out;
}

template <class Prior>
Vertex_matrix metric_times(const Discrete_geometry& g, const Prior& prior, const Vertex_matrix& v) {
  Vertex_matrix out;
  prior.apply(g, v, out);
  return out;
}

using fixtures::expect_invalid;

double mean_cotangent_weight(const Discrete_geometry& g) {
  double mean = 0;
  for (const auto& [i, j] : g.edges()) mean += g.cotangent_laplacian().coeff(i, j);
  return mean / static_cast<double>(g.edges().size());
}

// apply(apply_inverse(d)) = d, <(ML)^-1 d, e> = <d, (ML)^-1 e>, ML symmetric, and positivity.
template <class Prior>
void expect_consistent_prior(const Discrete_geometry& g, Prior& prior, const char* name) {
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 21);
  const Vertex_matrix e = fixtures::random_field(g.number_of_vertices(), 1.0, 22);
  prior.update(g);
  Vertex_matrix v, back, w;
  prior.apply_inverse(g, d, v);
  prior.apply(g, v, back);
  EXPECT_LT(fixtures::relative_error(back, d), 1e-9) << name;
  prior.apply_inverse(g, e, w);
  EXPECT_NEAR(v.cwiseProduct(e).sum(), d.cwiseProduct(w).sum(), 1e-9 * v.norm() * e.norm()) << name;
  EXPECT_GT(v.cwiseProduct(d).sum(), 0) << name;
  const Vertex_matrix Md = metric_times(g, prior, d);
  EXPECT_NEAR(Md.cwiseProduct(e).sum(), d.cwiseProduct(metric_times(g, prior, e)).sum(),
              1e-10 * Md.norm() * e.norm())
      << name;
}

}  // namespace

// ---------------------------------------------------------------- segmentation

TEST(PartSegmentation, InfersTheTreeJointsAndAPartitionOfUnity) {
  Discrete_geometry g = limb_geometry();
  const Part_segmentation s(g, slab_labels(g, {-1.2, 1.2}), band(0.05));
  ASSERT_EQ(s.number_of_parts(), 3);
  EXPECT_EQ(s.label_of_part(0), 10);
  EXPECT_EQ(s.label_of_part(2), 30);
  EXPECT_EQ(s.root(), 1);  // the middle slab has the most vertices
  EXPECT_EQ(s.parent(0), 1);
  EXPECT_EQ(s.parent(2), 1);
  EXPECT_EQ(s.parent(1), -1);
  EXPECT_EQ(s.depth(2), 1);
  // The joints lie on the cutting planes, near the axis of the ellipsoid.
  const double edge = 0.2;
  for (int k : {0, 2}) {
    const Eigen::RowVector3d c = s.joint(k, g.positions());
    EXPECT_NEAR(c.x() - 1, k == 0 ? -1.2 : 1.2, 0.5 * edge) << k;
    EXPECT_LT((c.tail<2>() - Eigen::RowVector2d(2, -1)).norm(), 0.1) << k;
  }
  // Partition of unity, weights in [0, 1], pure away from the boundaries, blended near them.
  const Eigen::MatrixXd phi = Eigen::MatrixXd(s.weights());
  EXPECT_LT((phi.rowwise().sum().array() - 1).abs().maxCoeff(), 1e-14);
  EXPECT_GE(phi.minCoeff(), 0.0);
  const double h = 0.05 * g.bounding_box_diagonal();
  int blended = 0;
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    const double x = g.positions()(i, 0) - 1;
    const double gap = std::min(std::abs(x - 1.2), std::abs(x + 1.2));
    const int own = s.part_of_vertex()[i];
    if (gap > h + edge) EXPECT_EQ(phi(i, own), 1.0) << i;
    if (gap < 0.5 * h) {
      EXPECT_LT(phi(i, own), 1.0) << i;
      EXPECT_GE(phi(i, own), 0.5 - 1e-12) << i;  // its own part dominates
      ++blended;
    }
  }
  EXPECT_GT(blended, 20);
  // Smooth across the band: neighbouring weights differ much less than across a hard cut (1),
  // and less the wider the band.
  auto largest_jump = [&](const Part_segmentation& seg) {
    double jump = 0;
    for (const auto& [i, j] : g.edges())
      jump = std::max(jump, Eigen::RowVectorXd(seg.weights().row(i) - seg.weights().row(j)).cwiseAbs().maxCoeff());
    return jump;
  };
  const double jump = largest_jump(s);
  EXPECT_LT(jump, 0.6);
  EXPECT_LT(largest_jump(Part_segmentation(g, slab_labels(g, {-1.2, 1.2}), band(0.1))), 0.75 * jump);
  // Subtree weights: the root's are 1, a leaf's are its own weights.
  const Eigen::MatrixXd sub = Eigen::MatrixXd(s.subtree_weights());
  EXPECT_LT((sub.col(1).array() - 1).abs().maxCoeff(), 1e-15);
  EXPECT_LT((sub.col(2) - phi.col(2)).norm(), 1e-15);
  // Band width 0: hard weights.
  const Part_segmentation hard(g, slab_labels(g, {-1.2, 1.2}), band(0));
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i)
    EXPECT_EQ(hard.weights().coeff(i, hard.part_of_vertex()[i]), 1.0);
  // Given weights (a probabilistic segmentation) replace the blended ones.
  Part_segmentation given = hard;
  given.set_weights(s.weights());
  EXPECT_LT((Eigen::MatrixXd(given.subtree_weights()) - sub).norm(), 1e-14);
  SMF::Sparse_matrix bad = s.weights();
  bad.coeffRef(0, 0) += 0.5;
  expect_invalid([&] { given.set_weights(bad); }, "the weights of vertex 0 sum to");
  bad.coeffRef(0, 0) = -0.5;
  expect_invalid([&] { given.set_weights(bad); }, "vertex 0 has a negative");
  expect_invalid([&] { given.set_weights(SMF::Sparse_matrix(3, 3)); }, "expected");
}

TEST(PartSegmentation, GivenTreeGivesDepthsAndNestedSubtreeWeights) {
  Discrete_geometry g = limb_geometry();
  // Four slabs 10 | 20 | 30 | 40 as a chain rooted at 20: 30 is 40's parent.
  const Part_segmentation s(g, slab_labels(g, {-1.2, 1.2, 2.1}), {{10, 20}, {30, 20}, {40, 30}},
                            band(0.05));
  EXPECT_EQ(s.root(), 1);
  EXPECT_EQ(s.depth(3), 2);
  EXPECT_EQ(s.parent(3), 2);
  EXPECT_EQ(s.breadth_first_order().front(), 1);
  EXPECT_EQ(s.breadth_first_order().back(), 3);
  const Eigen::MatrixXd phi = Eigen::MatrixXd(s.weights()), sub = Eigen::MatrixXd(s.subtree_weights());
  EXPECT_LT((sub.col(2) - phi.col(2) - phi.col(3)).norm(), 1e-14);
  EXPECT_TRUE(((sub.col(3).array()) <= sub.col(2).array() + 1e-15).all());
  // The tree carries over to another resolution of the same shape through the labels.
  const Part_segmentation::Tree expected{{10, 20}, {30, 20}, {40, 30}};
  EXPECT_EQ(s.tree(), expected);
  Discrete_geometry coarse = limb_geometry(3);
  const Part_segmentation c(coarse, slab_labels(coarse, {-1.2, 1.2, 2.1}), s.tree());
  for (int k = 0; k < 4; ++k) EXPECT_EQ(c.parent(k), s.parent(k)) << k;
}

TEST(PartSegmentation, RejectsBadLabelsAndTreesWithClearMessages) {
  Discrete_geometry g = limb_geometry(3);
  const std::vector<int> labels = slab_labels(g, {-1.2, 1.2});
  expect_invalid([&] { Part_segmentation(g, std::vector<int>(labels.begin(), labels.end() - 1)); },
                 "has " + std::to_string(labels.size() - 1) + " labels but the mesh has " +
                     std::to_string(labels.size()) + " vertices");
  // Both end caps labelled 10: part 10 has two components.
  std::vector<int> caps = labels;
  for (int& l : caps) l = l == 30 ? 10 : l;
  expect_invalid([&] { Part_segmentation(g, caps); }, "label 10 is not connected");
  // A tree naming a label no vertex has: an empty part.
  expect_invalid([&] { Part_segmentation(g, labels, {{10, 20}, {30, 20}, {50, 20}}); },
                 "label 50 is empty");
  // A cycle 10 -> 30 -> 10 (20 is then the only root).
  expect_invalid([&] { Part_segmentation(g, labels, {{10, 30}, {30, 10}}); }, "cycle");
  expect_invalid([&] { Part_segmentation(g, labels, {{10, 20}}); }, "several roots");
  expect_invalid([&] { Part_segmentation(g, labels, {{10, 20}, {10, 30}}); }, "two parents");
  expect_invalid([&] { Part_segmentation(g, labels, {{10, 30}, {30, 20}}); }, "shares no edge");
  expect_invalid([&] { Part_segmentation(g, labels, band(-1)); }, "band_width");
  // Two spheres in one mesh, one part each: no adjacency reaches the second.
  const fixtures::Matrices a = fixtures::icosphere(1), b = fixtures::icosphere(1, 1.0, {3, 0, 0});
  fixtures::Matrices two;
  two.V.resize(a.V.rows() + b.V.rows(), 3);
  two.V << a.V, b.V;
  two.F.resize(a.F.rows() + b.F.rows(), 3);
  two.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  std::vector<int> halves(static_cast<std::size_t>(two.V.rows()), 1);
  std::fill(halves.begin() + a.V.rows(), halves.end(), 2);
  expect_invalid([&] { Part_segmentation(Discrete_geometry(two.V, two.F), halves); },
                 "label 2 is not connected to the root part (label 1)");
  // A segmentation for another mesh.
  Discrete_geometry other = limb_geometry(2);
  SMF::Quasi_articulated_prior prior{Part_segmentation(g, labels)};
  expect_invalid([&] { prior.update(other); }, "vertices but the mesh has");
}

TEST(PartSegmentation, SplitsALabelOnSeveralComponentsIntoOnePartEach) {
  Discrete_geometry g = limb_geometry(3);
  const std::vector<int> labels = slab_labels(g, {-1.2, 1.2});
  // Both end caps labelled 10: two components, which the segmentation alone refuses.
  std::vector<int> caps = labels;
  for (int& l : caps) l = l == 30 ? 10 : l;
  std::vector<SMF::Split_part> splits;
  const std::vector<int> split = SMF::split_disconnected_parts(g, caps, &splits);
  ASSERT_EQ(splits.size(), 1u);
  EXPECT_EQ(splits[0].label, 10);
  ASSERT_EQ(splits[0].new_labels.size(), 1u);
  EXPECT_EQ(splits[0].new_labels[0], 21);  // above the largest input label, 20
  ASSERT_EQ(splits[0].sizes.size(), 2u);
  EXPECT_GE(splits[0].sizes[0], splits[0].sizes[1]);
  // The split labels are the slab labels up to renaming: each cap is one part again.
  std::map<int, int> renaming;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    auto [it, inserted] = renaming.emplace(labels[i], split[i]);
    EXPECT_EQ(it->second, split[i]) << "vertex " << i;
  }
  EXPECT_EQ(renaming.size(), 3u);
  EXPECT_EQ(renaming.at(20), 20);  // the connected middle label is kept
  const Part_segmentation s(g, split);
  EXPECT_EQ(s.number_of_parts(), 3);
  // Connected labels are returned unchanged and nothing is reported.
  splits.clear();
  EXPECT_EQ(SMF::split_disconnected_parts(g, labels, &splits), labels);
  EXPECT_TRUE(splits.empty());
  expect_invalid([&] { SMF::split_disconnected_parts(g, std::vector<int>(3, 0)); }, "labels but the mesh has");
}

// ---------------------------------------------------------------- quasi-articulated

TEST(QuasiArticulatedPrior, ArticulatedMotionsMoveByExactlyTheDocumentedFactors) {
  Discrete_geometry g = limb_geometry();
  const Part_segmentation s(g, slab_labels(g, {-1.2, 1.2}), band(0.05));
  SMF::Quasi_articulated_penalties penalties;
  penalties.rigid = 2e-3;
  penalties.articulated = 5e-2;
  SMF::Quasi_articulated_prior prior(s, penalties);
  prior.update(g);
  // Part 2 rotates about its joint, the rest stays: rigid on part 2 and fixed on the other
  // parts outside the band, blended across it.
  const Eigen::RowVector3d omega(0.2, -0.5, 0.9);
  const Vertex_matrix bend = prior.joint_rotation_field(g, 2, omega);
  const Eigen::RowVector3d c = s.joint(2, g.positions());
  int rigid_rows = 0;
  for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i) {
    const double w = s.weights().coeff(i, 2);
    if (w == 1.0) {
      EXPECT_LT((bend.row(i) - omega.cross(g.positions().row(i) - c)).norm(), 1e-15);
      ++rigid_rows;
    }
    if (w == 0.0) EXPECT_EQ(bend.row(i).norm(), 0.0);
  }
  EXPECT_GT(rigid_rows, 300);
  // Any articulated motion: a global rigid motion plus both joints bending.
  const Vertex_matrix a = bend + prior.joint_rotation_field(g, 0, {0.7, 0.1, -0.3}) +
                          prior.projections().rotation_field({0.3, 0.2, 0.1}) +
                          prior.projections().translation_field({0.1, -0.2, 0.05});
  const Vertex_matrix rigid = prior.projections().rigid(a);
  const Vertex_matrix expected = rigid / penalties.rigid + (a - rigid) / penalties.articulated;
  EXPECT_LT(fixtures::relative_error(velocity_of(g, prior, a), expected), 1e-10);
  EXPECT_LT(fixtures::relative_error(velocity_of(g, prior, bend), prior.projections().rigid(bend) / penalties.rigid +
                                                      (bend - prior.projections().rigid(bend)) /
                                                          penalties.articulated),
            1e-10);
  EXPECT_GT((a - rigid).norm(), 0.3 * a.norm());  // the test exercises the articulated part
  // A non-articulated field moves at speed 1.
  const Vertex_matrix v = fixtures::random_field(g.number_of_vertices(), 1.0, 3);
  const Vertex_matrix non_articulated = v - prior.articulated_projection(g, v);
  EXPECT_LT(fixtures::relative_error(velocity_of(g, prior, non_articulated), non_articulated), 1e-10);
}

TEST(QuasiArticulatedPrior, BlendedJointsMakeTheVelocityContinuous) {
  Discrete_geometry g = limb_geometry();
  const std::vector<int> labels = slab_labels(g, {-1.2, 1.2});
  // A pull on part 30 only: its articulated (rotation about the joint) response is large.
  Vertex_matrix pull = Vertex_matrix::Zero(g.number_of_vertices(), 3);
  for (Eigen::Index i = 0; i < pull.rows(); ++i)
    if (labels[i] == 30) pull.row(i) << 0, 1, 0;
  auto largest_relative_jump = [&](double width) {
    const Part_segmentation s(g, labels, band(width));
    SMF::Quasi_articulated_prior prior(s);
    prior.update(g);
    // The joint part of the velocity: articulated minus rigid (the non-articulated rest is the
    // pull itself, at speed 1; the rigid part is continuous anyway).
    const Vertex_matrix velocity = velocity_of(g, prior, pull);
    const Vertex_matrix v =
        prior.articulated_projection(g, velocity) - prior.projections().rigid(velocity);
    double jump = 0;
    for (const auto& [i, j] : g.edges()) jump = std::max(jump, (v.row(i) - v.row(j)).norm());
    return jump / v.rowwise().norm().maxCoeff();
  };
  const double hard = largest_relative_jump(0), blended = largest_relative_jump(0.05);
  EXPECT_GT(hard, 0.05);
  EXPECT_LT(blended, 0.5 * hard);
}

TEST(QuasiArticulatedPrior, ProjectionIsIdempotentAndMassOrthogonal) {
  Discrete_geometry g = limb_geometry();
  const Part_segmentation s(g, slab_labels(g, {-1.2, 1.2, 2.1}), band(0.05));
  SMF::Quasi_articulated_prior prior(s);
  prior.update(g);
  const Vertex_matrix v = fixtures::random_field(g.number_of_vertices(), 1.0, 5);
  const Vertex_matrix A = prior.articulated_projection(g, v);
  EXPECT_LT(fixtures::relative_error(prior.articulated_projection(g, A), A), 1e-12);
  const Vertex_matrix residual = v - A;
  const double scale = fixtures::mass_inner(g, v, v);
  for (int k : {0, 2, 3})
    for (int axis = 0; axis < 3; ++axis) {
      const Vertex_matrix f = prior.joint_rotation_field(g, k, Eigen::RowVector3d::Unit(axis));
      EXPECT_LT(std::abs(fixtures::mass_inner(g, residual, f)), 1e-12 * scale) << k;
      EXPECT_LT(fixtures::relative_error(prior.articulated_projection(g, f), f), 1e-12) << k;
    }
  EXPECT_LT(prior.projections().rigid(residual).norm(), 1e-12 * v.norm());
  EXPECT_GT(A.norm(), 0.01 * v.norm());
}

TEST(QuasiArticulatedPrior, WithOnePartItIsTheQuasiRigidPriorAndPenaltiesOneGiveL2) {
  Discrete_geometry g = limb_geometry(3);
  const Vertex_matrix v = fixtures::random_field(g.number_of_vertices(), 1.0, 7);
  const Vertex_matrix d = g.mass().asDiagonal() * v;
  SMF::Quasi_articulated_penalties penalties;
  penalties.rigid = 4e-3;
  SMF::Quasi_articulated_prior one_part(
      Part_segmentation(g, std::vector<int>(static_cast<std::size_t>(g.number_of_vertices()), 5)),
      penalties);
  SMF::Quasi_rigid_prior rigid({4e-3, 4e-3, 1.0});
  one_part.update(g);
  rigid.update(g);
  Vertex_matrix a, b;
  one_part.apply_inverse(g, d, a);
  rigid.apply_inverse(g, d, b);
  EXPECT_LT(fixtures::relative_error(a, b), 1e-12);
  EXPECT_LT(fixtures::relative_error(metric_times(g, one_part, v), metric_times(g, rigid, v)), 1e-12);
  // All penalties 1: L = Id, for a tree of four parts.
  SMF::Quasi_articulated_prior identity(
      Part_segmentation(g, slab_labels(g, {-1.2, 1.2, 2.1}), band(0.05)), {1.0, 1.0, 1.0});
  identity.update(g);
  SMF::L2_prior l2;
  l2.apply_inverse(g, d, b);
  identity.apply_inverse(g, d, a);
  EXPECT_LT(fixtures::relative_error(a, b), 1e-12);
  EXPECT_LT(fixtures::relative_error(metric_times(g, identity, v), d), 1e-12);
}

TEST(QuasiArticulatedPrior, HierarchicalPenaltiesGrowWithDepth) {
  Discrete_geometry g = limb_geometry();
  // Chain 20 (root) - 30 - 40, and 10: 40 is at depth 2.
  const Part_segmentation s(g, slab_labels(g, {-1.2, 1.2, 2.1}), band(0.05));
  ASSERT_EQ(s.depth(3), 2);
  auto rayleigh = [&](const SMF::Quasi_articulated_prior& prior, const Vertex_matrix& f) {
    const Vertex_matrix n = f - prior.projections().rigid(f);  // <n, ML n> / <n, M n>
    return metric_times(g, prior, n).cwiseProduct(n).sum() / fixtures::mass_inner(g, n, n);
  };
  SMF::Quasi_articulated_prior flat(s, {1e-3, 1e-2, 1.0});
  SMF::Quasi_articulated_prior hierarchical(s, {1e-3, 1e-2, 10.0});
  flat.update(g);
  hierarchical.update(g);
  EXPECT_DOUBLE_EQ(hierarchical.part_penalty(2), 1e-2);
  EXPECT_DOUBLE_EQ(hierarchical.part_penalty(3), 1e-1);
  const Vertex_matrix shallow = flat.joint_rotation_field(g, 2, {0.1, 0.4, 0.3});
  const Vertex_matrix deep = flat.joint_rotation_field(g, 3, {0.1, 0.4, 0.3});
  EXPECT_NEAR(rayleigh(flat, deep), 1e-2, 1e-12);
  EXPECT_NEAR(rayleigh(hierarchical, shallow), 1e-2, 1e-12);  // depth 1 comes first: exact
  const double q = rayleigh(hierarchical, deep);  // partly depth-1 motion, partly depth-2
  EXPECT_GT(q, 2e-2);
  EXPECT_LT(q, 1e-1);
}

// ---------------------------------------------------------------- quasi-isometric

// The text's form: per-edge stiffness 50, no rigid amplification.
SMF::Quasi_isometric_options text_isometric() {
  SMF::Quasi_isometric_options o;
  o.scale = SMF::Isometric_scale::per_edge;
  o.stiffness = 50;
  o.rigid_penalty = 1;
  return o;
}

TEST(QuasiIsometricPrior, LengthPreservingFieldsCostNothingAndStretchingCosts) {
  Discrete_geometry g = limb_geometry(3);
  SMF::Quasi_isometric_prior<> prior(text_isometric());
  prior.update(g);
  auto edge_energy = [&](const Discrete_geometry& geo, const auto& p, const Vertex_matrix& v) {
    return metric_times(geo, p, v).cwiseProduct(v).sum() - fixtures::mass_inner(geo, v, v);  // lambda_iso sum w (dv.d)^2
  };
  const SMF::Rigid_motion_projections P(g.positions(), g.mass());
  const Vertex_matrix rigid = P.rotation_field({0.3, -1, 0.4}) + P.translation_field({1, 2, 3});
  EXPECT_LT(std::abs(edge_energy(g, prior, rigid)), 1e-12 * fixtures::mass_inner(g, rigid, rigid));
  const Vertex_matrix stretch = P.scaling_field(1.0);
  EXPECT_GT(edge_energy(g, prior, stretch), 1.0 * fixtures::mass_inner(g, stretch, stretch));
  // Random fields: the edge term is never negative (clamped weights keep ML SPD).
  for (unsigned seed : {1u, 2u, 3u})
    EXPECT_GT(edge_energy(g, prior, fixtures::random_field(g.number_of_vertices(), 1.0, seed)), 0.0);
  // The stretched mesh has negative cotangent weights; their edges get 0.1 x the mean weight.
  const SMF::Sparse_matrix ML = prior.interleaved_metric_matrix(g);
  const double mean = mean_cotangent_weight(g);
  int negative = 0;
  for (const auto& [i, j] : g.edges()) {
    if (g.cotangent_laplacian().coeff(i, j) >= 0) continue;
    ++negative;
    const Eigen::Vector3d d = (g.positions().row(i) - g.positions().row(j)).transpose();
    const Eigen::Matrix3d block = Eigen::MatrixXd(ML.block(3 * i, 3 * j, 3, 3));
    EXPECT_NEAR(-d.dot(block * d) / (50 * d.squaredNorm() * d.squaredNorm()), 0.1 * mean, 1e-12 * mean);
  }
  EXPECT_GT(negative, 0);

  // A flat sheet bending out of its plane keeps every edge length to first order.
  const int n = 12;
  fixtures::Matrices sheet;
  sheet.V.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sheet.V.row(i * n + j) << i + 0.3 * (j % 2), j * 0.9, 0;
  sheet.F.resize(2 * (n - 1) * (n - 1), 3);
  for (int i = 0, f = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      sheet.F.row(f++) << i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1;
      sheet.F.row(f++) << i * n + j, (i + 1) * n + j + 1, i * n + j + 1;
    }
  Discrete_geometry flat(sheet.V, sheet.F);
  SMF::Quasi_isometric_options with_extra = text_isometric();
  with_extra.extra_edges = {{0, n * n - 1}};
  SMF::Quasi_isometric_prior<> sheet_prior(text_isometric()), sheet_prior_extra(with_extra);
  sheet_prior.update(flat);
  sheet_prior_extra.update(flat);
  Vertex_matrix bend = Vertex_matrix::Zero(n * n, 3);
  bend.col(2) = fixtures::random_field(n * n, 1.0, 9).col(0);
  EXPECT_LT(std::abs(edge_energy(flat, sheet_prior, bend)), 1e-13 * fixtures::mass_inner(flat, bend, bend));
  // In-plane noise stretches edges; the extra edge adds exactly its own term.
  Vertex_matrix shear = fixtures::random_field(n * n, 1.0, 10);
  shear.col(2).setZero();
  const double e = edge_energy(flat, sheet_prior, shear);
  EXPECT_GT(e, 0.0);
  const double mean_flat = mean_cotangent_weight(flat);
  const Eigen::RowVector3d dx = flat.positions().row(0) - flat.positions().row(n * n - 1);
  const double extra = 50 * mean_flat * std::pow((shear.row(0) - shear.row(n * n - 1)).dot(dx), 2);
  EXPECT_NEAR(edge_energy(flat, sheet_prior_extra, shear) - e, extra, 1e-9 * (e + extra));
}

TEST(QuasiIsometricPrior, IsScaleInvariant) {
  Discrete_geometry g = limb_geometry(2);
  const Vertex_matrix d = fixtures::random_field(g.number_of_vertices(), 1.0, 4);
  SMF::Quasi_isometric_prior<> prior;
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
  SMF::Quasi_isometric_options bad;
  bad.extra_edges = {{0, 0}};
  SMF::Quasi_isometric_prior<> bad_prior(bad);
  expect_invalid([&] { bad_prior.update(g); }, "extra edge (0, 0)");
  bad.stiffness = -1;
  expect_invalid([&] { SMF::Quasi_isometric_prior<> p(bad); }, "stiffness");
}

// ---------------------------------------------------------------- rigid + H1

TEST(RigidSobolevPrior, RigidFieldsMoveByOneOverThePenaltyAndTheRestIsSmoothed) {
  Discrete_geometry g = limb_geometry(3);
  SMF::Rigid_sobolev_prior<> prior(2e-3, 1e-2);
  prior.update(g);
  const auto& P = prior.projections();
  const Vertex_matrix rigid = P.rotation_field({0.2, 0.3, -0.7}) + P.translation_field({1, 0, -1});
  EXPECT_LT(fixtures::relative_error(velocity_of(g, prior, rigid), rigid / 2e-3), 1e-10);
  // The identity (Id - Pi_R)^T = M (Id - Pi_R) M^-1, in the Euclidean pairing.
  const Vertex_matrix u = fixtures::random_field(g.number_of_vertices(), 1.0, 1);
  const Vertex_matrix w = fixtures::random_field(g.number_of_vertices(), 1.0, 2);
  const Vertex_matrix Qu = g.mass().asDiagonal() *
                           (g.mass().cwiseInverse().asDiagonal() * u - P.rigid(g.mass().cwiseInverse().asDiagonal() * u));
  EXPECT_NEAR(u.cwiseProduct(w - P.rigid(w)).sum(), Qu.cwiseProduct(w).sum(), 1e-12 * u.norm() * w.norm());
  // The velocity's rigid part is the gradient's, scaled; its non-rigid part is smooth.
  const Vertex_matrix noise = fixtures::random_field(g.number_of_vertices(), 1.0, 3);
  const Vertex_matrix v = velocity_of(g, prior, noise);
  EXPECT_LT(fixtures::relative_error(P.rigid(v), P.rigid(noise) / 2e-3), 1e-10);
  auto normalized_dirichlet = [&](const Vertex_matrix& x) {  // -tr(x^T L x) / |x|_M^2
    return -(x.transpose() * (g.cotangent_laplacian() * x)).trace() / fixtures::mass_inner(g, x, x);
  };
  const Vertex_matrix noise_rest = noise - P.rigid(noise);
  EXPECT_LT(normalized_dirichlet(v - P.rigid(v)), 0.2 * normalized_dirichlet(noise_rest));
  EXPECT_THROW(SMF::Rigid_sobolev_prior<>(0.0), SMF::Invalid_input);
  // Explicit steps move a rigid velocity rigidly, even a large one: edge lengths are kept.
  Vertex_matrix moved;
  prior.move(g.positions(), rigid, 2.0, moved);
  for (const auto& [i, j] : g.edges())
    EXPECT_NEAR((moved.row(i) - moved.row(j)).norm(),
                (g.positions().row(i) - g.positions().row(j)).norm(), 1e-12);
  EXPECT_GT((moved - g.positions()).norm(), 0.5 * g.positions().norm());
}

// ---------------------------------------------------------------- all three

TEST(MatchingPriors, ApplyInvertsApplyInverseAndTheInverseIsSymmetricPositive) {
  Discrete_geometry g = limb_geometry(3);
  SMF::Quasi_articulated_prior articulated(
      Part_segmentation(g, slab_labels(g, {-1.2, 1.2, 2.1}), band(0.05)), {1e-3, 1e-2, 10.0});
  SMF::Quasi_isometric_prior<> isometric;
  SMF::Quasi_isometric_prior<SMF::internal::Quasi_isometric_solver> isometric_pcg;
  SMF::Rigid_sobolev_prior<> rigid_h1(1e-3, 1e-2);
  SMF::Rigid_sobolev_prior<> rigid_h2(1e-3, 1e-2, 1e-4);
  expect_consistent_prior(g, articulated, "quasi-articulated");
  expect_consistent_prior(g, isometric, "quasi-isometric");
  expect_consistent_prior(g, isometric_pcg, "quasi-isometric, PCG");
  expect_consistent_prior(g, rigid_h1, "rigid + H1");
  expect_consistent_prior(g, rigid_h2, "rigid + H2");
}

TEST(MatchingPriors, OnCgalsHandWithGrownParts) {
  const std::string path = fixtures::cgal_sample_mesh("hand.off");
  if (path.empty()) GTEST_SKIP() << "CGAL sample meshes (libcgal-demo) not installed";
  fixtures::Mesh mesh;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
  Discrete_geometry g = Discrete_geometry::from_mesh(mesh);
  // Six connected parts grown breadth-first from spread-out seeds.
  const auto P = static_cast<std::size_t>(g.number_of_vertices());
  std::vector<int> labels(P, -1);
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < 6; ++k) labels[queue.emplace_back(k * P / 6)] = static_cast<int>(k);
  for (std::size_t n = 0; n < queue.size(); ++n)
    for (int j : g.one_rings()[queue[n]])
      if (labels[j] < 0) labels[j] = labels[queue[n]], queue.push_back(static_cast<std::size_t>(j));
  const Part_segmentation s(g, labels);
  SMF::Quasi_articulated_prior articulated(s, {1e-3, 1e-2, 10.0});
  articulated.update(g);
  for (int k = 0; k < s.number_of_parts(); ++k) {
    if (k == s.root()) continue;
    const Vertex_matrix f = articulated.joint_rotation_field(g, k, {0.3, -0.1, 0.5});
    const Vertex_matrix rigid = articulated.projections().rigid(f);
    EXPECT_LT(fixtures::relative_error(articulated.articulated_projection(g, f), f), 1e-10) << k;
    if (s.depth(k) == 1)  // shallowest joints: exact factor 1/mu
      EXPECT_LT(fixtures::relative_error(velocity_of(g, articulated, f), rigid / 1e-3 + (f - rigid) / 1e-2), 1e-9) << k;
  }
  SMF::Quasi_isometric_prior<> isometric;
  SMF::Rigid_sobolev_prior<> rigid_h1;
  expect_consistent_prior(g, articulated, "quasi-articulated on the hand");
  expect_consistent_prior(g, isometric, "quasi-isometric on the hand");
  expect_consistent_prior(g, rigid_h1, "rigid + H1 on the hand");
}

TEST(MatchingPriors, FlowsTowardsAnArticulatedPoseDecreaseTheEnergyMonotonically) {
  Discrete_geometry rest = limb_geometry(3);
  const std::vector<int> labels = slab_labels(rest, {-1.2, 1.2});
  const Part_segmentation s(rest, labels, band(0.05));
  // Target: part 30 bent by 30 degrees about its joint, then the whole shape moved rigidly.
  Vertex_matrix target = rest.positions();
  const Eigen::RowVector3d c = s.joint(2, rest.positions());
  const Eigen::Matrix3d bend = fixtures::rotation(30, {0, 0, 1});
  for (Eigen::Index i = 0; i < target.rows(); ++i)
    if (labels[i] == 30) target.row(i) = (target.row(i) - c) * bend.transpose() + c;
  target = fixtures::rigidly_moved(target, fixtures::rotation(10, {1, 1, 0}), {0.2, 0.1, 0});
  const SMF::Point_constraint_energy energy = SMF::Point_constraint_energy::all_vertices(
      target, Eigen::VectorXd::Constant(target.rows(), 1.0 / target.rows()));
  auto run = [&](auto& prior, const char* name, bool implicit) {
    Discrete_geometry g = rest;
    std::vector<double> energies;
    SMF::Flow_options options;
    options.time_step = implicit ? 1.0 : 0;
    auto np = CGAL::parameters::number_of_iterations(12).visitor(fixtures::Energy_recorder{&energies});
    const SMF::Flow_result r = implicit ? SMF::implicit_euler_flow(g, energy, prior, options, np)
                                        : SMF::explicit_euler_flow(g, energy, prior, options, np);
    EXPECT_TRUE(r.ok()) << name << ": " << SMF::to_string(r.status);
    EXPECT_GE(energies.size(), 5u) << name;
    double previous = r.initial_energy;
    for (double x : energies) {
      EXPECT_LE(x, previous) << name;
      previous = x;
    }
    EXPECT_LT(r.final_energy, 0.7 * r.initial_energy) << name << (implicit ? " implicit" : " explicit");
  };
  SMF::Quasi_articulated_prior articulated(s);
  SMF::Quasi_isometric_prior<> isometric;
  SMF::Rigid_sobolev_prior<> rigid_h1;
  for (bool implicit : {false, true}) {
    run(articulated, "quasi-articulated", implicit);
    run(isometric, "quasi-isometric", implicit);
    run(rigid_h1, "rigid + H1", implicit);
  }
}
