// Cortical surface matching: flattening, the curve constraint energy, field transfer, metrics,
// and recovery of a known warp of a synthetic folded surface.
#include <CGAL/Surface_mesh_matching/Curve_constraint_energy.h>
#include <CGAL/Cortical_surface_matching/cortical_metrics.h>
#include <CGAL/Cortical_surface_matching/folded_sphere.h>
#include <CGAL/Cortical_surface_matching/label_boundary.h>
#include <CGAL/Cortical_surface_matching/match_cortical_surfaces.h>
#include <CGAL/Cortical_surface_matching/partial_flattening.h>
#include <CGAL/Cortical_surface_matching/transfer_fields.h>

#include <gtest/gtest.h>

#include <random>

namespace CSM = CGAL::Cortical_surface_matching;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using SMF::Face_matrix;
using SMF::Vertex_matrix;

namespace {

CSM::internal::Mesh mesh_of(const Vertex_matrix& V, const Face_matrix& F) {
  return CSM::internal::mesh_from_matrices(V, F, "test mesh");
}

double mean_error(const Vertex_matrix& a, const Vertex_matrix& b) { return (a - b).rowwise().norm().mean(); }

Vertex_matrix rows_of(const Vertex_matrix& X, const std::vector<int>& rows) {
  Vertex_matrix out(Eigen::Index(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) out.row(Eigen::Index(k)) = X.row(rows[k]);
  return out;
}

// A folded surface and its rigidly moved, smoothly warped copy (same connectivity: vertex i of
// the copy is where vertex i went).
struct Warped_pair {
  CSM::Folded_sphere folded;
  Vertex_matrix target;
};
Warped_pair warped_pair(int grooves = 12) {
  Warped_pair p;
  CSM::Folded_sphere_options o;
  o.grooves = grooves;
  p.folded = CSM::make_folded_sphere(o);
  p.target = CSM::warped(p.folded.positions, 8, 3, 1.5, 120);
  return p;
}

CSM::Cortical_matching_options fast_options() {
  CSM::Cortical_matching_options o;
  o.matching.iterations_per_stage = 50;
  return o;
}

}  // namespace

TEST(Partial_flattening, reduces_mean_curvature_and_keeps_connectivity) {
  const CSM::Folded_sphere s = CSM::make_folded_sphere();
  CSM::internal::Mesh mesh = mesh_of(s.positions, s.faces);
  const SMF::Discrete_geometry before(s.positions, s.faces);
  CSM::Flattening_options o;
  o.steps = 3;
  o.volume_control = 1;
  const SMF::Flow_result r = CSM::partially_flatten(mesh, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.iterations, 3);
  const SMF::Discrete_geometry after = SMF::Discrete_geometry::from_mesh(mesh);
  EXPECT_EQ(after.faces(), s.faces);
  // normalized by the size: plain fairing also shrinks, which alone lowers the integral
  const double h_before = CSM::total_absolute_mean_curvature(before) / std::sqrt(before.area());
  const double h_after = CSM::total_absolute_mean_curvature(after) / std::sqrt(after.area());
  EXPECT_LT(h_after, 0.8 * h_before);
}

TEST(Partial_flattening, volume_control_keeps_the_volume) {
  const CSM::Folded_sphere s = CSM::make_folded_sphere();
  const SMF::Discrete_geometry before(s.positions, s.faces);
  CSM::Flattening_options o;
  o.steps = 3;
  o.volume_control = 1;
  CSM::Flattening_options controlled_options = o;
  controlled_options.volume_control = 1e-6;
  CSM::internal::Mesh controlled = mesh_of(s.positions, s.faces), plain = controlled;
  ASSERT_TRUE(CSM::partially_flatten(controlled, controlled_options).ok());
  ASSERT_TRUE(CSM::partially_flatten(plain, o).ok());
  const SMF::Discrete_geometry c = SMF::Discrete_geometry::from_mesh(controlled), p = SMF::Discrete_geometry::from_mesh(plain);
  EXPECT_NEAR(c.volume() / before.volume(), 1.0, 0.01);
  EXPECT_LT(p.volume() / before.volume(), 0.99);
  EXPECT_LT(std::abs(c.volume() / before.volume() - 1), 0.2 * std::abs(p.volume() / before.volume() - 1));
  // it flattens too
  EXPECT_LT(CSM::total_absolute_mean_curvature(c), 0.9 * CSM::total_absolute_mean_curvature(before));
  // the default solver tolerance (1e-8) gives the surface of a 1e-12 solve, to 1e-6 of its size
  controlled_options.solver_tolerance = 1e-12;
  CSM::internal::Mesh tight = mesh_of(s.positions, s.faces);
  ASSERT_TRUE(CSM::partially_flatten(tight, controlled_options).ok());
  const SMF::Discrete_geometry t = SMF::Discrete_geometry::from_mesh(tight);
  EXPECT_LT((t.positions() - c.positions()).cwiseAbs().maxCoeff(), 1e-6 * before.bounding_box_diagonal());
}

TEST(Partial_flattening, rejects_bad_options) {
  const CSM::Folded_sphere s = CSM::make_folded_sphere();
  CSM::internal::Mesh mesh = mesh_of(s.positions, s.faces);
  CSM::Flattening_options o;
  o.steps = 0;
  EXPECT_THROW(CSM::partially_flatten(mesh, o), SMF::Invalid_input);
  o = CSM::Flattening_options();
  o.solver_tolerance = 0;
  EXPECT_THROW(CSM::partially_flatten(mesh, o), SMF::Invalid_input);
}

TEST(Curve_constraint_energy, differential_matches_finite_differences) {
  CSM::Folded_sphere_options fo;
  fo.subdivisions = 2;
  const CSM::Folded_sphere s = CSM::make_folded_sphere(fo);
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  Vertex_matrix points(17, 3);
  for (Eigen::Index j = 0; j < points.rows(); ++j)
    points.row(j) = s.positions.row(j * 7 % s.positions.rows()) + 5 * Eigen::RowVector3d(normal(random), normal(random), normal(random));
  const std::vector<int> chain{3, 10, 11, 25, 40, 41, 60};
  const std::vector<int> second{3, 70, 71};  // vertex 3 in two curves
  for (double alpha : {2.0, 4.0}) {
    const SMM::Curve_constraint_energy energy({{chain, points, 1.5}, {second, points.topRows(5), 0.5}}, alpha, 2.0);
    SMF::Discrete_geometry g(s.positions, s.faces);
    Vertex_matrix dE;
    energy.differential(g, dE);
    const double h = 1e-5;
    double worst = 0, scale = 0;
    for (Eigen::Index i = 0; i < g.number_of_vertices(); ++i)
      for (int a = 0; a < 3; ++a) {
        Vertex_matrix X = s.positions;
        X(i, a) += h;
        g.set_positions(X);
        const double plus = energy.value(g);
        X(i, a) -= 2 * h;
        g.set_positions(X);
        const double minus = energy.value(g);
        worst = std::max(worst, std::abs((plus - minus) / (2 * h) - dE(i, a)));
        scale = std::max(scale, std::abs(dE(i, a)));
      }
    g.set_positions(s.positions);
    EXPECT_GT(scale, 0);
    EXPECT_LT(worst, 1e-6 * scale) << "alpha " << alpha;
    // zero away from the chains; the linearization reproduces the differential
    EXPECT_EQ(dE.row(0).norm(), 0);
    SMF::Sparse_matrix A;
    Vertex_matrix B;
    energy.linearization(g, A, B);
    EXPECT_LT((A * s.positions + B - dE).norm(), 1e-10 * dE.norm());
    EXPECT_GE(energy.value(g), 0);
  }
}

TEST(Curve_constraint_energy, vanishes_on_the_curve_and_rejects_bad_input) {
  CSM::Folded_sphere_options fo;
  fo.subdivisions = 1;
  const CSM::Folded_sphere s = CSM::make_folded_sphere(fo);
  const std::vector<int> chain{1, 2, 5};
  const SMM::Curve_constraint_energy on({{chain, rows_of(s.positions, chain), 1}}, 2, 1e-3);
  const SMF::Discrete_geometry g(s.positions, s.faces);
  // a soft distance: about (n^(1/(2 alpha)) - 1) eps for identical point sets, far below a shifted copy's
  EXPECT_LT(on.value(g), 1e-3);
  const SMM::Curve_constraint_energy shifted({{chain, rows_of(s.positions, chain).rowwise() + Eigen::RowVector3d(0, 0, 1), 1}}, 2, 1e-3);
  EXPECT_GT(shifted.value(g), 0.9);
  EXPECT_LT(shifted.value(g), 2.0);
  EXPECT_THROW(SMM::Curve_constraint_energy({{{}, s.positions, 1}}), SMF::Invalid_input);
  EXPECT_THROW(SMM::Curve_constraint_energy({{chain, s.positions, -1}}), SMF::Invalid_input);
  const SMM::Curve_constraint_energy out_of_range({{{1, 100000}, s.positions, 1}});
  EXPECT_THROW(out_of_range.value(g), SMF::Invalid_input);
}

TEST(Field_transfer, identity_on_identical_surfaces) {
  const CSM::Folded_sphere s = CSM::make_folded_sphere();
  const std::vector<CSM::Surface_point> located = CSM::locate_points(s.positions, s.positions, s.faces);
  EXPECT_EQ(CSM::transfer_labels(located, s.labels), s.labels);
  EXPECT_EQ(CSM::transfer_labels(located, s.labels, CSM::Label_rule::nearest_corner), s.labels);
  EXPECT_LT((CSM::evaluate_points(located, s.positions) - s.positions).norm(), 1e-9);
  SMF::Vector field = s.positions.col(0);
  EXPECT_LT((CSM::transfer_scalars(located, field) - field).norm(), 1e-9);
  EXPECT_EQ(CSM::transfer_labels_by_nearest_point(s.positions, s.labels, s.positions), s.labels);
  EXPECT_EQ(CSM::transfer_labels_to_subject(s.positions, s.faces, s.labels, s.positions), s.labels);
  EXPECT_THROW(CSM::transfer_labels_to_subject(s.positions, s.faces, {1, 2}, s.positions), SMF::Invalid_input);
}

TEST(Field_transfer, majority_and_nearest_corner_on_a_face) {
  CSM::Surface_point p;
  p.face = 0;
  p.corners = {0, 1, 2};
  p.weights = {0.45, 0.3, 0.25};
  // corners labelled 7, 4, 4: majority 4 (weight 0.55) although corner 0 is nearest
  EXPECT_EQ(CSM::transfer_labels({p}, {7, 4, 4})[0], 4);
  EXPECT_EQ(CSM::transfer_labels({p}, {7, 4, 4}, CSM::Label_rule::nearest_corner)[0], 7);
  // all different: the nearest corner breaks the tie
  p.weights = {0.2, 0.3, 0.5};
  EXPECT_EQ(CSM::transfer_labels({p}, {7, 4, 9})[0], 9);
  EXPECT_EQ(CSM::transfer_labels({p}, {4, 7, 4})[0], 4);
  // equal totals (0.5 and 0.5): the nearest corner's label
  p.weights = {0.5, 0.3, 0.2};
  EXPECT_EQ(CSM::transfer_labels({p}, {7, 4, 4})[0], 7);
  EXPECT_NEAR(CSM::transfer_scalars({p}, SMF::Vector::LinSpaced(3, 0, 2))(0), 0.3 + 0.4, 1e-12);
  EXPECT_THROW(CSM::transfer_labels({p}, {1, 2}), SMF::Invalid_input);
}

TEST(Field_transfer, locating_with_normals_keeps_to_the_facing_wall_of_a_fold) {
  // The two walls of a fold: the floor z = 0 faces up, the roof z = 1 faces down. The point at
  // z = 0.6 with an upward normal is closer to the roof, which turns its back on it: with
  // normals it lands on the floor below it; the points near the floor stay there. Reversing
  // every normal (surfaces oriented against each other) changes nothing.
  Vertex_matrix V(8, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1;
  Face_matrix F(4, 3);
  F << 0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6;
  Vertex_matrix points(3, 3), normals(3, 3);
  points << 1.2, 0.8, 0.6, 0.5, 0.5, 0.1, 1.5, 1.5, 0.2;
  normals << 0, 0, 1, 0, 0, 1, 0, 0, 1;
  auto height = [&](const std::vector<CSM::Surface_point>& located, int i) {
    return CSM::evaluate_points(located, V)(i, 2);
  };
  const std::vector<CSM::Surface_point> closest = CSM::locate_points(points, V, F);
  EXPECT_DOUBLE_EQ(height(closest, 0), 1);
  for (const Vertex_matrix& n : {normals, Vertex_matrix(-normals)}) {
    const std::vector<CSM::Surface_point> facing = CSM::locate_points(points, V, F, n);
    const Vertex_matrix p = CSM::evaluate_points(facing, V);
    EXPECT_LT((p.row(0) - Eigen::RowVector3d(1.2, 0.8, 0)).norm(), 1e-12);
    EXPECT_LT((p.row(1) - Eigen::RowVector3d(0.5, 0.5, 0)).norm(), 1e-12);
    EXPECT_LT((p.row(2) - Eigen::RowVector3d(1.5, 1.5, 0)).norm(), 1e-12);
    for (const CSM::Surface_point& s : facing) {
      EXPECT_NEAR(s.weights[0] + s.weights[1] + s.weights[2], 1, 1e-12);
      for (double w : s.weights) EXPECT_GE(w, 0);
    }
  }
  EXPECT_THROW(CSM::locate_points(points, V, F, Vertex_matrix(normals.topRows(2))), SMF::Invalid_input);
}

TEST(Metrics, dice_and_curve_distance_known_answers) {
  const CSM::Dice_scores d = CSM::dice_scores({0, 1, 1, 2, 2, 2}, {0, 1, 2, 2, 2, 0});
  ASSERT_EQ(d.per_label.size(), 2u);  // label 0 left out
  EXPECT_NEAR(d.per_label.at(1), 2.0 * 1 / 3, 1e-12);
  EXPECT_NEAR(d.per_label.at(2), 2.0 * 2 / 6, 1e-12);
  EXPECT_NEAR(d.mean, (2.0 / 3 + 2.0 / 3) / 2, 1e-12);
  EXPECT_THROW(CSM::dice_scores({1}, {1, 2}), SMF::Invalid_input);
  Vertex_matrix a(2, 3), b(1, 3);
  a << 0, 0, 0, 2, 0, 0;
  b << 0, 1, 0;
  EXPECT_NEAR(CSM::mean_curve_distance(a, b), ((1 + std::sqrt(5.0)) / 2 + 1) / 2, 1e-12);
}

TEST(Label_boundary, vertices_of_a_next_to_b) {
  Face_matrix F(2, 3);
  F << 0, 1, 2, 1, 3, 2;
  EXPECT_EQ(CSM::label_boundary(F, {1, 1, 2, 3}, 1, 2), (std::vector<int>{0, 1}));
  EXPECT_EQ(CSM::label_boundary(F, {1, 1, 2, 3}, 1, 3), (std::vector<int>{1}));
  EXPECT_THROW(CSM::label_boundary(F, {1, 1, 2, 3}, 1, 5), SMF::Invalid_input);  // no label 5
  EXPECT_THROW(CSM::label_boundary(F, {1, 2, 2, 3}, 1, 3), SMF::Invalid_input);  // not adjacent
}

TEST(Cortical_matching, recovers_a_known_warp) {
  const Warped_pair p = warped_pair();
  const CSM::internal::Mesh S = mesh_of(p.folded.positions, p.folded.faces), T = mesh_of(p.target, p.folded.faces);
  const CSM::Cortical_match m = CSM::match_cortical_surfaces(S, T, {}, fast_options());
  ASSERT_FALSE(m.failed());
  const double before = mean_error(p.folded.positions, p.target), after = mean_error(m.mapped, p.target);
  std::cout << "mean vertex error before " << before << ", after " << after << "\n";
  EXPECT_LT(after, 0.05 * before);
  // the subject's labels carried back to the template: the template's own labels
  const CSM::Dice_scores d = CSM::dice_scores(p.folded.labels, CSM::transfer_labels(m.on_subject, p.folded.labels));
  EXPECT_GT(d.mean, 0.95);
  // and the template's labels carried to the subject
  const CSM::Dice_scores inverse =
      CSM::dice_scores(p.folded.labels, CSM::transfer_labels_by_nearest_point(m.mapped, p.folded.labels, p.target));
  EXPECT_GT(inverse.mean, 0.95);
  const CSM::Dice_scores located =
      CSM::dice_scores(p.folded.labels, CSM::transfer_labels_to_subject(m.mapped, p.folded.faces, p.folded.labels, p.target));
  EXPECT_GT(located.mean, 0.95);
}

TEST(Cortical_matching, a_curve_constraint_brings_its_curves_closer) {
  // with fewer grooves the surface distance alone ends in a local minimum far from the answer
  const Warped_pair p = warped_pair(6);
  const CSM::internal::Mesh S = mesh_of(p.folded.positions, p.folded.faces), T = mesh_of(p.target, p.folded.faces);
  const CSM::Cortical_matching_options o = fast_options();
  const std::vector<int> chain = CSM::label_boundary(p.folded.faces, p.folded.labels, 1, 2);
  const CSM::Curve_pair curve{chain, rows_of(p.target, chain), 1.0};
  const CSM::Cortical_match without = CSM::match_cortical_surfaces(S, T, {}, o);
  const CSM::Cortical_match with = CSM::match_cortical_surfaces(S, T, {curve}, o);
  const double d_without = CSM::mean_curve_distance(rows_of(without.mapped, chain), curve.subject_points);
  const double d_with = CSM::mean_curve_distance(rows_of(with.mapped, chain), curve.subject_points);
  std::cout << "mean curve distance without " << d_without << ", with " << d_with << "\n";
  EXPECT_LT(d_with, 0.8 * d_without);
}

TEST(Cortical_matching, rejects_curves_out_of_range) {
  const CSM::Folded_sphere s = CSM::make_folded_sphere();
  const CSM::internal::Mesh S = mesh_of(s.positions, s.faces);
  const CSM::Curve_pair bad{{0, int(s.positions.rows())}, s.positions.topRows(2), 1.0};
  EXPECT_THROW(CSM::match_cortical_surfaces(S, S, {bad}), SMF::Invalid_input);
}
