// Layer 3 distances: differentials against finite differences, the neighbourhood form against
// the exact one, convergence to the Hausdorff distance, symmetry and identity.
#include <CGAL/Surface_mesh_matching/Pseudo_L2_energy.h>
#include <CGAL/Surface_mesh_matching/Pseudo_hausdorff_energy.h>

#include <CGAL/Polygon_mesh_processing/distance.h>

#include "expect_invalid.h"
#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using SMF::Discrete_geometry;
using SMF::Vertex_matrix;

namespace {

Discrete_geometry perturbed_sphere(int levels, double noise, unsigned seed,
                                   Eigen::RowVector3d shift = Eigen::RowVector3d::Zero()) {
  fixtures::Matrices m = fixtures::icosphere(levels);
  m.V += fixtures::random_field(m.V.rows(), noise, seed);
  m.V.rowwise() += shift;
  return Discrete_geometry(m.V, m.F);
}

// The faces of an icosphere with all their vertices above height z, as a mesh of its own.
Discrete_geometry upper_cap(int levels, double z) {
  const fixtures::Matrices full = fixtures::icosphere(levels);
  std::vector<int> kept(std::size_t(full.V.rows()), -1);
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < full.F.rows(); ++f)
    if (full.V(full.F(f, 0), 2) > z && full.V(full.F(f, 1), 2) > z && full.V(full.F(f, 2), 2) > z)
      faces.push_back(full.F.row(f));
  Vertex_matrix V(0, 3);
  SMF::Face_matrix F(Eigen::Index(faces.size()), 3);
  int n = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      int& k = kept[std::size_t(faces[f](c))];
      if (k < 0) {
        V.conservativeResize(++n, 3);
        V.row(k = n - 1) = full.V.row(faces[f](c));
      }
      F(Eigen::Index(f), c) = k;
    }
  return Discrete_geometry(V, F);
}

// Exact Hausdorff distance between the vertex sets (brute force).
double vertex_hausdorff(const Vertex_matrix& X, const Vertex_matrix& Y) {
  auto one_sided = [](const Vertex_matrix& A, const Vertex_matrix& B) {
    double worst = 0;
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      worst = std::max(worst, (B.rowwise() - A.row(i)).rowwise().squaredNorm().minCoeff());
    return std::sqrt(worst);
  };
  return std::max(one_sided(X, Y), one_sided(Y, X));
}

template <class Energy>
void expect_gradient_matches_central_differences(const Energy& energy, Discrete_geometry g,
                                                 const char* name) {
  Vertex_matrix dE;
  energy.differential(g, dE);
  const Vertex_matrix X = g.positions();
  const double h = 1e-6 * g.bounding_box_diagonal();
  double worst = 0;
  for (Eigen::Index i = 0; i < X.rows(); i += std::max<Eigen::Index>(1, X.rows() / 25))
    for (int c = 0; c < 3; ++c) {
      Vertex_matrix Xp = X, Xm = X;
      Xp(i, c) += h;
      Xm(i, c) -= h;
      g.set_positions(Xp);
      const double ep = energy.value(g);
      g.set_positions(Xm);
      const double em = energy.value(g);
      worst = std::max(worst, std::abs((ep - em) / (2 * h) - dE(i, c)));
    }
  EXPECT_LT(worst, 1e-6 * dE.cwiseAbs().maxCoeff()) << name;
}

}  // namespace

TEST(PseudoHausdorff, DifferentialMatchesFiniteDifferences) {
  // Symmetric, and each side alone (S = (1/A_X) sum_i M_ii / f_i, or the target's sum), masses
  // frozen: all pairs, curvature-enhanced, and nearest neighbourhoods (only the taken side's sets
  // are built one-sided).
  const Discrete_geometry X = perturbed_sphere(2, 0.05, 1, {0.2, 0, 0});
  const Discrete_geometry Y = perturbed_sphere(2, 0.05, 2);
  for (double alpha : {2.0, 4.0})
    for (SMM::Distance_sides sides : {SMM::Distance_sides::symmetric, SMM::Distance_sides::template_to_target,
                                      SMM::Distance_sides::target_to_template}) {
      SCOPED_TRACE("sides " + std::to_string(int(sides)) + ", alpha " + std::to_string(alpha));
      SMM::Distance_options options;
      options.alpha = alpha;
      options.epsilon = 1e-2;
      expect_gradient_matches_central_differences(SMM::Pseudo_hausdorff_energy(Y, X, options, sides), X, "all pairs");
      options.curvature_weight = 0.5;
      options.curvature_smoothing = 0.3;
      expect_gradient_matches_central_differences(SMM::Pseudo_hausdorff_energy(Y, X, options, sides), X, "curvature");
    }
  const Discrete_geometry near = perturbed_sphere(2, 0.03, 5, {0.02, 0, 0});
  const Discrete_geometry dense = perturbed_sphere(3, 0.0, 6);
  SMM::Distance_options nearest;
  nearest.neighbourhood = SMM::Neighbourhood::nearest;
  for (SMM::Distance_sides sides : {SMM::Distance_sides::template_to_target, SMM::Distance_sides::target_to_template}) {
    expect_gradient_matches_central_differences(SMM::Pseudo_hausdorff_energy(dense, near, nearest, sides), near,
                                                "one-sided nearest");
    expect_gradient_matches_central_differences(SMM::Pseudo_L2_energy(dense, near, nearest, sides), near,
                                                "one-sided L2 nearest");
  }
}

TEST(PseudoL2, DifferentialMatchesFiniteDifferencesBothSides) {
  const Discrete_geometry X = perturbed_sphere(2, 0.05, 3, {0, 0.1, 0});
  const Discrete_geometry Y = perturbed_sphere(2, 0.05, 4);
  SMM::Distance_options options;
  options.epsilon = 1e-2;
  expect_gradient_matches_central_differences(SMM::Pseudo_L2_energy(Y, X, options), X, "symmetric");
  expect_gradient_matches_central_differences(
      SMM::Pseudo_L2_energy(Y, X, options, SMM::Distance_sides::template_to_target), X, "template to target");
  expect_gradient_matches_central_differences(
      SMM::Pseudo_L2_energy(Y, X, options, SMM::Distance_sides::target_to_template), X, "target to template");
}

TEST(PseudoHausdorff, OneSidedIsTheSoftMaximumOfTheTemplatesDistanceToTheTarget) {
  // Known answers. A template that is part of the target (the upper cap of a sphere) is at
  // distance ~0 from it one-sided, while the reverse side and the symmetric distance see the
  // missing part. A copy translated by t lies at one-sided distance ~t: the value approaches
  // the exact one-sided vertex Hausdorff distance max_i min_j |x_i - y_j| as alpha grows.
  const Discrete_geometry sphere = perturbed_sphere(3, 0.0, 1), cap = upper_cap(3, 0.3);
  SMM::Distance_options options;
  options.neighbourhood = SMM::Neighbourhood::nearest;
  const double scale = sphere.bounding_box_diagonal();
  const double from_cap =
      SMM::Pseudo_hausdorff_energy(sphere, cap, options, SMM::Distance_sides::template_to_target).value(cap);
  const double to_cap =
      SMM::Pseudo_hausdorff_energy(sphere, cap, options, SMM::Distance_sides::target_to_template).value(cap);
  const double both = SMM::Pseudo_hausdorff_energy(sphere, cap, options).value(cap);
  EXPECT_LT(std::abs(from_cap), 2 * options.epsilon * scale);
  EXPECT_GT(to_cap, 0.5);  // the lower pole is 1.3 radii from the cap
  EXPECT_GE(both, to_cap);

  const double t = 0.1;
  const Discrete_geometry shifted = perturbed_sphere(2, 0.0, 1, {t, 0, 0});
  const Discrete_geometry target = perturbed_sphere(4, 0.0, 2);
  auto one_sided_vertex_hausdorff = [&] {
    double worst = 0;
    for (Eigen::Index i = 0; i < shifted.number_of_vertices(); ++i)
      worst = std::max(worst, (target.positions().rowwise() - shifted.positions().row(i)).rowwise().squaredNorm().minCoeff());
    return std::sqrt(worst);
  };
  const double exact = one_sided_vertex_hausdorff();
  EXPECT_NEAR(exact, t, 0.02 * t);  // the target is dense: the vertex distance is the surface one
  double previous_error = std::numeric_limits<double>::infinity();
  for (double alpha : {4.0, 16.0, 64.0, 256.0}) {
    SMM::Distance_options o;
    o.alpha = alpha;
    o.epsilon = 1e-4;
    o.neighbourhood = SMM::Neighbourhood::nearest;
    const double value =
        SMM::Pseudo_hausdorff_energy(target, shifted, o, SMM::Distance_sides::template_to_target).value(shifted);
    EXPECT_LE(value, SMM::Pseudo_hausdorff_energy(target, shifted, o).value(shifted)) << alpha;  // one of S's sums
    const double error = std::abs(value - exact);
    EXPECT_LT(error, previous_error) << alpha;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.05 * t);
}

TEST(PseudoHausdorff, NearestNeighbourhoodDifferentialMatchesFiniteDifferences) {
  // Within one neighbourhood configuration the restricted energy is smooth: steps of 1e-6
  // of the diagonal do not change the sets on this generic configuration.
  const Discrete_geometry X = perturbed_sphere(2, 0.03, 5, {0.02, 0, 0});
  const Discrete_geometry Y = perturbed_sphere(3, 0.0, 6);
  SMM::Distance_options options;
  options.neighbourhood = SMM::Neighbourhood::nearest;
  expect_gradient_matches_central_differences(SMM::Pseudo_hausdorff_energy(Y, X, options), X, "nearest");
}

TEST(PseudoHausdorff, FixedNeighbourhoodsMakeTheEnergySmoothAlongLongSteps) {
  // Along a segment long enough to change the nearest neighbourhoods (a shift of a tenth of the
  // radius), E(X1) - E(X0) must equal the integral of the directional derivative (Simpson's
  // rule), which holds for a smooth function only: with the neighbourhoods fixed at X0 it does;
  // with neighbourhoods that follow the positions the energy jumps and it does not.
  const Discrete_geometry X0 = perturbed_sphere(2, 0.03, 5);
  const Discrete_geometry Y = perturbed_sphere(3, 0.02, 6);
  const Vertex_matrix step = Vertex_matrix::Constant(X0.number_of_vertices(), 3, 0.0).rowwise() +
                             Eigen::RowVector3d(0.1, 0.05, 0);
  SMM::Distance_options options;
  options.neighbourhood = SMM::Neighbourhood::nearest;
  options.padding = 0.2;
  auto mismatch = [&](bool fixed) {
    const SMM::Pseudo_hausdorff_energy energy(Y, X0, options);
    if (fixed) energy.update(X0);
    auto at = [&](double t) { return Discrete_geometry(X0.positions() + t * step, X0.faces()); };
    const int n = 200;
    double integral = 0;
    for (int k = 0; k <= n; ++k) {
      Vertex_matrix dE;
      energy.differential(at(double(k) / n), dE);
      integral += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * dE.cwiseProduct(step).sum() / (3.0 * n);
    }
    const double difference = energy.value(at(1)) - energy.value(at(0));
    return std::abs(integral - difference) / std::abs(difference);
  };
  const double fixed = mismatch(true), following = mismatch(false);
  EXPECT_LT(fixed, 1e-6);
  EXPECT_GT(following, 1e-3);
}

TEST(PseudoHausdorff, CandidateMarginNeverChangesTheNeighbourhoods) {
  // The margin only decides how often the kd-tree is searched: along a path of updates with
  // moves below and beyond it (a drifting, rotating, noisy template), the energy and its
  // differential equal, bit for bit, those of neighbourhoods searched afresh at every update
  // (margin 0).
  const Discrete_geometry X0 = perturbed_sphere(2, 0.03, 11);
  const Discrete_geometry Y = perturbed_sphere(3, 0.02, 12);
  SMM::Distance_options fresh;
  fresh.neighbourhood = SMM::Neighbourhood::nearest;
  fresh.neighbourhood_margin = 0;
  SMM::Distance_options reused = fresh;
  reused.neighbourhood_margin = 2;
  const SMM::Pseudo_hausdorff_energy searched_each_time(Y, X0, fresh), with_margin(Y, X0, reused);
  Vertex_matrix X = X0.positions();
  int compared = 0;
  for (int k = 0; k < 40; ++k) {
    const double angle = 0.01 * k;  // small steps early, a large jump every tenth update
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    const double jump = k % 10 == 9 ? 0.2 : 0.004 * k;
    X = (X0.positions() * R.transpose()).rowwise() + Eigen::RowVector3d(jump, 0.5 * jump, 0);
    X += fixtures::random_field(X.rows(), 0.002, unsigned(100 + k));
    const Discrete_geometry g(X, X0.faces());
    searched_each_time.update(g);
    with_margin.update(g);
    Vertex_matrix d_fresh, d_reused;
    searched_each_time.differential(g, d_fresh);
    with_margin.differential(g, d_reused);
    EXPECT_EQ(searched_each_time.value(g), with_margin.value(g)) << "update " << k;
    EXPECT_EQ((d_fresh - d_reused).cwiseAbs().maxCoeff(), 0.0) << "update " << k;
    ++compared;
  }
  EXPECT_EQ(compared, 40);
}

TEST(PseudoHausdorff, TheNeighbourhoodLimitOnlyDropsTheFarthestMembers) {
  // A template half a radius away from a dense target: its padded neighbourhoods hold dozens of
  // target points. With a limit L each holds its L nearest; a limit above every size changes
  // nothing (bit for bit), the matcher's L = 16 keeps the differential's direction (cosine 0.97:
  // the kept points are the patch around the nearest one, which the dropped ones surround), and
  // the limited energy is still smooth with its sets fixed.
  const Discrete_geometry X = perturbed_sphere(2, 0.01, 21, {0.5, 0, 0});
  const Discrete_geometry Y = perturbed_sphere(4, 0.005, 22);
  SMM::Distance_options unlimited;
  unlimited.neighbourhood = SMM::Neighbourhood::nearest;
  SMM::Distance_options every = unlimited, limited = unlimited;
  every.neighbourhood_limit = int(Y.number_of_vertices());
  limited.neighbourhood_limit = 16;
  const SMM::Pseudo_hausdorff_energy E0(Y, X, unlimited), E_every(Y, X, every), E16(Y, X, limited);
  Vertex_matrix d0, d_every, d16;
  E0.differential(X, d0);
  E_every.differential(X, d_every);
  E16.differential(X, d16);
  EXPECT_EQ(E0.value(X), E_every.value(X));
  EXPECT_EQ((d0 - d_every).cwiseAbs().maxCoeff(), 0.0);
  const double cosine = d0.cwiseProduct(d16).sum() / (d0.norm() * d16.norm());
  EXPECT_GT(cosine, 0.95) << cosine;
  EXPECT_NE(E0.value(X), E16.value(X));  // the limit did act
  E16.update(X);
  expect_gradient_matches_central_differences(E16, X, "limited");
  SMM::Distance_options negative = unlimited;
  negative.neighbourhood_limit = -1;
  fixtures::expect_invalid([&] { SMM::Pseudo_hausdorff_energy(Y, X, negative); }, "neighbourhood_limit");
}

TEST(PseudoHausdorff, NearestNeighbourhoodAgreesWithExactFormOnAlignedShapes) {
  // Stated tolerance: the differentials point the same way (cosine > 0.97) at every alpha; the
  // values differ by the normalization (the all-pairs sums are averages over the whole target,
  // which inflates the soft minimum by up to Q^(1/(2 alpha))), so they meet as alpha grows:
  // within 6% at alpha = 64.
  const Discrete_geometry X = perturbed_sphere(3, 0.01, 7, {0.01, 0, 0});
  const Discrete_geometry Y = perturbed_sphere(3, 0.01, 8);
  double previous_gap = std::numeric_limits<double>::infinity();
  for (double alpha : {4.0, 16.0, 64.0}) {
    SMM::Distance_options options;
    options.alpha = alpha;
    const SMM::Pseudo_hausdorff_energy exact(Y, X, options);
    options.neighbourhood = SMM::Neighbourhood::nearest;
    options.padding = 1.0;
    const SMM::Pseudo_hausdorff_energy nearest(Y, X, options);
    Vertex_matrix a, b;
    exact.differential(X, a);
    nearest.differential(X, b);
    EXPECT_GT(a.cwiseProduct(b).sum() / (a.norm() * b.norm()), 0.97) << alpha;
    const double gap = std::abs(nearest.value(X) - exact.value(X)) / exact.value(X);
    EXPECT_LT(gap, previous_gap) << alpha;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 0.06);
}

TEST(PseudoHausdorff, ApproachesTheVertexHausdorffDistanceAsAlphaGrows) {
  const Discrete_geometry X = perturbed_sphere(2, 0.0, 1, {0.15, 0, 0});
  const Discrete_geometry Y = perturbed_sphere(2, 0.02, 9);
  const double exact = vertex_hausdorff(X.positions(), Y.positions());
  double previous_error = std::numeric_limits<double>::infinity();
  for (double alpha : {2.0, 8.0, 32.0, 128.0, 512.0}) {
    SMM::Distance_options options;
    options.alpha = alpha;
    options.epsilon = 1e-4;
    const double value = SMM::Pseudo_hausdorff_energy(Y, X, options).value(X);
    const double error = std::abs(value - exact);
    EXPECT_LT(error, previous_error) << alpha;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.03 * exact);
}

TEST(PseudoHausdorff, IsCloseToCgalsSurfaceHausdorffDistanceOnDenseMeshes) {
  fixtures::Matrices mx = fixtures::icosphere(4), my = fixtures::icosphere(4);
  mx.V.col(0) *= 1.1;
  const Discrete_geometry X(mx.V, mx.F), Y(my.V, my.F);
  SMM::Distance_options options;
  options.alpha = 128;
  options.epsilon = 1e-4;
  options.neighbourhood = SMM::Neighbourhood::nearest;
  const double soft = SMM::Pseudo_hausdorff_energy(Y, X, options).value(X);
  const double cgal = CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
      fixtures::to_mesh(mx), fixtures::to_mesh(my), 1e-5);
  EXPECT_NEAR(soft, cgal, 0.05 * cgal);
}

TEST(Distances, AreSymmetricAndNearZeroForIdenticalMeshes) {
  const Discrete_geometry X = perturbed_sphere(2, 0.04, 10, {0.1, 0.2, 0});
  const Discrete_geometry Y = perturbed_sphere(2, 0.04, 11);
  SMM::Distance_options tiny_epsilon;  // eps is relative to the target: make it negligible
  tiny_epsilon.epsilon = 1e-9;
  const double h_xy = SMM::Pseudo_hausdorff_energy(Y, X, tiny_epsilon).value(X);
  EXPECT_NEAR(h_xy, SMM::Pseudo_hausdorff_energy(X, Y, tiny_epsilon).value(Y), 1e-7 * h_xy);
  const double l_xy = SMM::Pseudo_L2_energy(Y, X, tiny_epsilon).value(X);
  EXPECT_NEAR(l_xy, SMM::Pseudo_L2_energy(X, Y, tiny_epsilon).value(Y), 1e-7 * l_xy);
  SMM::Distance_options options;
  const double scale = Y.bounding_box_diagonal();
  const double self_h = SMM::Pseudo_hausdorff_energy(Y, Y, options).value(Y);
  const double self_l2 = SMM::Pseudo_L2_energy(Y, Y, options).value(Y);
  EXPECT_GE(self_h, -1e-15);
  EXPECT_LT(self_h, 2 * options.epsilon * scale);
  EXPECT_LT(std::abs(self_l2), 2 * options.epsilon * scale);
  EXPECT_GT(SMM::Pseudo_hausdorff_energy(Y, X, options).value(X), 10 * self_h);
}

TEST(PseudoL2, OneSidedIgnoresWhatTheOtherSideLacks) {
  // The cap is the upper part of the sphere: the side from the cap ~ 0 whichever mesh is the
  // template, the symmetric distance clearly not.
  const Discrete_geometry sphere(fixtures::icosphere(3).V, fixtures::icosphere(3).F), cap = upper_cap(3, 0.3);
  SMM::Distance_options options;
  const double partial_template =
      SMM::Pseudo_L2_energy(sphere, cap, options, SMM::Distance_sides::template_to_target).value(cap);
  const double partial_target =
      SMM::Pseudo_L2_energy(cap, sphere, options, SMM::Distance_sides::target_to_template).value(sphere);
  const double both = SMM::Pseudo_L2_energy(sphere, cap, options).value(cap);
  for (double one : {partial_template, partial_target}) {
    EXPECT_LT(std::abs(one), 2 * options.epsilon * sphere.bounding_box_diagonal());
    EXPECT_GT(both, 20 * std::abs(one));
  }
  // and the missing side is what the symmetric distance adds
  const double from_sphere =
      SMM::Pseudo_L2_energy(cap, sphere, options, SMM::Distance_sides::template_to_target).value(sphere);
  EXPECT_NEAR(SMM::Pseudo_L2_energy(cap, sphere, options).value(sphere), partial_target + from_sphere,
              1e-9 * both);
}

namespace {
// Largest differences of the grid form from the exact one at the template's vertices: the
// value, relative to the exact value, and the differential, relative to its largest row.
struct Grid_error {
  double value, differential;
};
template <class Energy>
Grid_error grid_error(const Discrete_geometry& Y, const Discrete_geometry& X, SMM::Distance_options options,
                      double spacing) {
  const Energy exact(Y, X, options, SMM::Distance_sides::template_to_target);
  options.precomputed_grid = true;
  options.grid_spacing = spacing;
  const Energy grid(Y, X, options, SMM::Distance_sides::template_to_target);
  Vertex_matrix d_exact, d_grid;
  exact.differential(X, d_exact);
  grid.differential(X, d_grid);
  return {std::abs(grid.value(X) - exact.value(X)) / std::abs(exact.value(X)),
          (d_grid - d_exact).rowwise().norm().maxCoeff() / d_exact.rowwise().norm().maxCoeff()};
}
}  // namespace

TEST(PrecomputedGrid, InterpolatesTheOneSidedDistancesWithinABoundThatShrinksWithTheSpacing) {
  // Template vertices at pseudo-random radii in a shell around a 162-vertex sphere of radius ~1
  // (mean edge length 0.26), all pairs (so that the sampled field is smooth), the grid at 1/2,
  // 1/4 and 1/8 of the mean edge length. The soft distance has a kink of width ~eps at the
  // target's vertices, so the bound depends on the distance from the surface:
  // - off the surface (shells 0.5-0.7 and 1.2-1.4, one to two edge lengths away) the errors fall
  //   like h^2: the value's by more than 3x per halving, the differential's by more than 2.5x
  //   (differentiating the interpolated value would give 2x), and at 1/4 edge length they are
  //   below 5e-3 (value, relative) and 0.1 (largest differential row error over the largest row);
  // - near it (shell 0.9-1.1) the interpolation smears the kink over a cell: the differential's
  //   error falls like h only, and stays large within a cell of the surface (below 0.6 at 1/4),
  //   the value's is below 4e-2 at 1/4.
  const Discrete_geometry Y = perturbed_sphere(2, 0.02, 31);
  auto shell = [](double low, double high) {
    fixtures::Matrices m = fixtures::icosphere(3);
    for (Eigen::Index i = 0; i < m.V.rows(); ++i)
      m.V.row(i) *= low + (high - low) * double((i * 7919) % 1000) / 1000;
    return Discrete_geometry(m.V, m.F);
  };
  SMM::Distance_options options;
  options.epsilon = 1e-2;
  for (auto [low, high] : {std::pair(0.5, 0.7), std::pair(1.2, 1.4), std::pair(0.9, 1.1)}) {
    const Discrete_geometry X = shell(low, high);
    const bool near = low == 0.9;
    for (int distance = 0; distance < 2; ++distance) {
      std::vector<Grid_error> e;
      for (double spacing : {0.5, 0.25, 0.125})
        e.push_back(distance == 0 ? grid_error<SMM::Pseudo_L2_energy>(Y, X, options, spacing)
                                  : grid_error<SMM::Pseudo_hausdorff_energy>(Y, X, options, spacing));
      const std::string where = std::to_string(low) + "-" + std::to_string(high) + (distance == 0 ? " L2" : " Hausdorff");
      for (std::size_t k = 1; k < e.size(); ++k) {
        EXPECT_GT(e[k - 1].differential, (near ? 1.5 : 2.5) * e[k].differential) << where << " " << k;
        if (!near) EXPECT_GT(e[k - 1].value, 3 * e[k].value) << where << " " << k;
      }
      EXPECT_LT(e[1].value, near ? 4e-2 : 5e-3) << where;
      EXPECT_LT(e[1].differential, near ? 0.6 : 0.1) << where;
    }
  }
}

TEST(PrecomputedGrid, LinearizationReproducesTheDifferentialAndFarPointsAreExact) {
  // A x + B = dE at the state (the implicit step's consistency), and a template far outside the
  // grid's box is evaluated exactly (nearest form: its neighbourhoods searched afresh, as the
  // exact form does without fixed sets).
  const Discrete_geometry Y = perturbed_sphere(2, 0.02, 32);
  const Discrete_geometry X = perturbed_sphere(2, 0.02, 33, {0.05, 0, 0});
  SMM::Distance_options options;
  options.precomputed_grid = true;
  const SMM::Pseudo_L2_energy grid(Y, X, options, SMM::Distance_sides::template_to_target);
  EXPECT_GT(grid.correspondence().grid_nodes(), 1000u);
  SMF::Sparse_matrix A;
  Vertex_matrix B, dE;
  grid.linearization(X, A, B);
  grid.differential(X, dE);
  EXPECT_LT((A * X.positions() + B - dE).norm(), 1e-12 * dE.norm());

  const Discrete_geometry far = perturbed_sphere(2, 0.02, 33, {5, 0, 0});
  options.neighbourhood = SMM::Neighbourhood::nearest;
  const SMM::Pseudo_hausdorff_energy on_grid(Y, far, options, SMM::Distance_sides::template_to_target);
  options.precomputed_grid = false;
  const SMM::Pseudo_hausdorff_energy exact(Y, far, options, SMM::Distance_sides::template_to_target);
  Vertex_matrix a, b;
  on_grid.differential(far, a);
  exact.differential(far, b);
  EXPECT_NEAR(on_grid.value(far), exact.value(far), 1e-12 * exact.value(far));
  EXPECT_LT((a - b).norm(), 1e-12 * b.norm());
}

TEST(BadInput, DistanceOptionsAreChecked) {
  const Discrete_geometry Y = perturbed_sphere(1, 0, 1);
  auto make = [&](SMM::Distance_options o) { return SMM::Pseudo_hausdorff_energy(Y, Y, o); };
  SMM::Distance_options o;
  o.alpha = 0.5;
  EXPECT_THROW(make(o), SMF::Invalid_input);
  o = {};
  o.epsilon = 0;
  EXPECT_THROW(make(o), SMF::Invalid_input);
  o = {};
  o.padding = 2;
  EXPECT_THROW(make(o), SMF::Invalid_input);
  o = {};
  o.neighbourhood_margin = -1;
  EXPECT_THROW(make(o), SMF::Invalid_input);
  const SMM::Pseudo_hausdorff_energy energy(Y, Y);
  EXPECT_THROW(energy.value(perturbed_sphere(2, 0, 1)), SMF::Invalid_input);  // wrong vertex count
  // the precomputed grid: a positive spacing, a bounded size, the template-to-target side only,
  // no curvature term
  const auto one_sided = SMM::Distance_sides::template_to_target;
  for (double spacing : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    o = {};
    o.precomputed_grid = true;
    o.grid_spacing = spacing;
    fixtures::expect_invalid([&] { SMM::Pseudo_L2_energy(Y, Y, o, one_sided); }, "grid_spacing must be positive");
  }
  o = {};
  o.precomputed_grid = true;
  o.grid_max_nodes = 100;
  fixtures::expect_invalid([&] { SMM::Pseudo_L2_energy(Y, Y, o, one_sided); }, "more than grid_max_nodes");
  o = {};
  o.precomputed_grid = true;
  o.grid_padding = -0.1;
  fixtures::expect_invalid([&] { SMM::Pseudo_L2_energy(Y, Y, o, one_sided); }, "grid_padding");
  o = {};
  o.precomputed_grid = true;
  for (auto sides : {SMM::Distance_sides::symmetric, SMM::Distance_sides::target_to_template})
    fixtures::expect_invalid([&] { SMM::Pseudo_hausdorff_energy(Y, Y, o, sides); }, "template-to-target");
  o.curvature_weight = 1;
  fixtures::expect_invalid([&] { SMM::Pseudo_L2_energy(Y, Y, o, one_sided); }, "curvature");
}
