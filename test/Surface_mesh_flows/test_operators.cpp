// Layer 1: discrete operators on analytic shapes and their algebraic invariants; the sparse
// Cholesky factorization of their SPD systems; the restarted GMRES of the non-symmetric ones.
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Sparse_cholesky.h>
#include <CGAL/Surface_mesh_flows/internal/restarted_gmres.h>

#include <unsupported/Eigen/KroneckerProduct>

#include <cmath>

#include "test_fixtures.h"

#include <gtest/gtest.h>

namespace SMF = CGAL::Surface_mesh_flows;
using SMF::Discrete_geometry;
using SMF::Vertex_matrix;

namespace {

Discrete_geometry sphere_geometry(int levels, double r, SMF::Mass_kind kind = SMF::Mass_kind::barycentric) {
  fixtures::Matrices m = fixtures::icosphere(levels, r);
  return Discrete_geometry(m.V, m.F, kind);
}

}  // namespace

TEST(Operators, SphereAreaAndVolumeConvergeQuadratically) {
  const double r = 2.0;
  double previous_area_error = 0, previous_volume_error = 0;
  for (int level = 3; level <= 5; ++level) {
    Discrete_geometry g = sphere_geometry(level, r);
    const double area_error = std::abs(g.area() - 4 * M_PI * r * r) / (4 * M_PI * r * r);
    const double volume_error = std::abs(g.volume() - 4 * M_PI * r * r * r / 3) / (4 * M_PI * r * r * r / 3);
    if (level > 3) {  // halving the edge length divides an O(h^2) error by about 4
      EXPECT_GT(previous_area_error / area_error, 3.5);
      EXPECT_GT(previous_volume_error / volume_error, 3.5);
    }
    previous_area_error = area_error;
    previous_volume_error = volume_error;
  }
  EXPECT_LT(previous_area_error, 2e-3);
  EXPECT_LT(previous_volume_error, 3e-3);
}

TEST(Operators, GaussBonnetHoldsExactlyOnClosedAndOpenMeshes) {
  for (double scale : {1e-8, 1.0, 1e8}) {
    Discrete_geometry g = sphere_geometry(4, scale);
    EXPECT_NEAR(g.angle_defect().sum(), 4 * M_PI, 1e-9) << "scale " << scale;
  }
  // An open cap (the upper half of a sphere, a disk): sum of defects incl. boundary = 2 pi chi = 2 pi.
  fixtures::Matrices m = fixtures::icosphere(3);
  std::vector<int> keep(m.V.rows(), -1);
  Vertex_matrix V(0, 3);
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    bool upper = true;
    for (int c = 0; c < 3; ++c) upper = upper && m.V(m.F(f, c), 2) > 0.1;
    if (upper) faces.push_back(m.F.row(f));
  }
  SMF::Face_matrix F(static_cast<Eigen::Index>(faces.size()), 3);
  int n = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      int& k = keep[faces[f](c)];
      if (k < 0) {
        k = n++;
        V.conservativeResize(n, 3);
        V.row(k) = m.V.row(faces[f](c));
      }
      F(static_cast<Eigen::Index>(f), c) = k;
    }
  Discrete_geometry cap(V, F);
  EXPECT_FALSE(cap.is_closed());
  EXPECT_NEAR(cap.angle_defect().sum(), 2 * M_PI, 1e-9);
}

TEST(Operators, GaussBonnetOnCgalSampleMeshesOfHigherGenus) {
  const std::string path = fixtures::cgal_sample_mesh("elephant.off");
  if (path.empty()) GTEST_SKIP() << "CGAL sample meshes (libcgal-demo) not installed";
  fixtures::Mesh mesh;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
  Discrete_geometry g = Discrete_geometry::from_mesh(mesh);
  const double chi = double(num_vertices(mesh)) - double(num_edges(mesh)) + double(num_faces(mesh));
  EXPECT_NEAR(g.angle_defect().sum(), 2 * M_PI * chi, 1e-8);
  EXPECT_NE(chi, 2.0);  // elephant.off has genus 3
}

TEST(Operators, CotangentLaplacianIsSymmetricWithZeroRowSumsAndNegativeSemidefinite) {
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V += fixtures::random_field(m.V.rows(), 0.02, 7);  // irregular, some obtuse angles
  Discrete_geometry g(m.V, m.F);
  const SMF::Sparse_matrix& L = g.cotangent_laplacian();
  EXPECT_LT((SMF::Sparse_matrix(L.transpose()) - L).norm(), 1e-12 * L.norm());
  EXPECT_LT((L * Eigen::VectorXd::Ones(L.rows())).cwiseAbs().maxCoeff(), 1e-12 * L.norm());
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Eigen::VectorXd x = fixtures::random_field(L.rows(), 1.0, seed).col(0);
    EXPECT_LE(x.dot(L * x), 1e-12 * x.squaredNorm() * L.norm());
  }
  // -X^T L X / 2 is the Dirichlet energy; for the embedding itself it equals the area.
  const Vertex_matrix& X = g.positions();
  const double dirichlet = -0.5 * (X.transpose() * (L * X)).trace();
  EXPECT_NEAR(dirichlet, g.area(), 1e-10 * g.area());
}

TEST(Operators, MassSumsToAreaForBothKinds) {
  fixtures::Matrices m = fixtures::icosphere(3);
  m.V += fixtures::random_field(m.V.rows(), 0.03, 3);
  for (auto kind : {SMF::Mass_kind::barycentric, SMF::Mass_kind::mixed_voronoi}) {
    Discrete_geometry g(m.V, m.F, kind);
    double area = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      area += 0.5 * (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0))).cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0))).norm();
    EXPECT_NEAR(g.mass().sum(), area, 1e-12 * area);
    EXPECT_GT(g.mass().minCoeff(), 0);
  }
}

TEST(Operators, MeanCurvatureNormalOnSphereIsMinusTwoOverRadiusTimesNormal) {
  // Pointwise K X with Voronoi masses converges; with barycentric masses only in the mean
  // (the icosphere's cells are not barycentric-uniform), which is what each check states.
  const double r = 3.0;
  for (auto kind : {SMF::Mass_kind::mixed_voronoi, SMF::Mass_kind::barycentric}) {
    double previous_error = 1;
    for (int level = 3; level <= 5; ++level) {
      Discrete_geometry g = sphere_geometry(level, r, kind);
      const Vertex_matrix& KX = g.mean_curvature_normal();
      const Vertex_matrix& N = g.vertex_normals();
      double worst = 0, weighted = 0;
      for (Eigen::Index i = 0; i < KX.rows(); ++i) {
        const double e = (KX.row(i) + (2.0 / r) * N.row(i)).norm() / (2.0 / r);
        worst = std::max(worst, e);
        weighted += g.mass()(i) * e * e;
      }
      const double error = kind == SMF::Mass_kind::mixed_voronoi ? worst : std::sqrt(weighted / g.area());
      EXPECT_LT(error, previous_error);
      previous_error = error;
    }
    EXPECT_LT(previous_error, kind == SMF::Mass_kind::mixed_voronoi ? 2e-3 : 6e-3);
  }
}

TEST(Operators, NormalsAreOutwardUnitVectorsOnSphere) {
  Discrete_geometry g = sphere_geometry(3, 1.0);
  const Vertex_matrix& N = g.vertex_normals();
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    EXPECT_NEAR(N.row(i).norm(), 1.0, 1e-12);
    EXPECT_GT(N.row(i).dot(g.positions().row(i).normalized()), 0.999);
  }
}

TEST(Operators, CachedQuantitiesAreInvalidatedWhenPositionsChange) {
  Discrete_geometry g = sphere_geometry(2, 1.0);
  const double a1 = g.area();
  g.set_positions(2.0 * g.positions());
  EXPECT_NEAR(g.area(), 4 * a1, 1e-12);
  Discrete_geometry fresh(g.positions(), g.faces());
  EXPECT_NEAR((g.mean_curvature_normal() - fresh.mean_curvature_normal()).norm(), 0, 1e-12);
}


// After set_positions the Laplacian is refilled in the first assembly's pattern: it must be
// the fresh assembly's matrix bit for bit, pattern and values, for positions that change every
// cotangent (an irregular perturbation, not a scaling).
TEST(Operators, RefilledLaplacianEqualsAFreshAssemblyExactly) {
  Discrete_geometry g = sphere_geometry(3, 1.0);
  const SMF::Sparse_matrix before = g.cotangent_laplacian();
  Vertex_matrix X = g.positions();
  for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) *= 1 + 0.2 * std::sin(7.0 * i);
  g.set_positions(X);
  const SMF::Sparse_matrix& refilled = g.cotangent_laplacian();
  const SMF::Sparse_matrix fresh = SMF::cotangent_laplacian(X, g.faces());
  ASSERT_EQ(refilled.nonZeros(), fresh.nonZeros());
  for (Eigen::Index c = 0; c <= fresh.outerSize(); ++c) ASSERT_EQ(refilled.outerIndexPtr()[c], fresh.outerIndexPtr()[c]);
  for (Eigen::Index k = 0; k < fresh.nonZeros(); ++k) {
    ASSERT_EQ(refilled.innerIndexPtr()[k], fresh.innerIndexPtr()[k]);
    ASSERT_EQ(refilled.valuePtr()[k], fresh.valuePtr()[k]) << "entry " << k;
  }
  EXPECT_GT((refilled - before).norm(), 0.1 * before.norm());  // the values were refilled
}
TEST(Operators, OneRingsAndEdgesMatchEuler) {
  Discrete_geometry g = sphere_geometry(2, 1.0);
  const Eigen::Index V = g.number_of_vertices(), F = g.faces().rows();
  EXPECT_EQ(V - static_cast<Eigen::Index>(g.edges().size()) + F, 2);
  std::size_t degree_sum = 0;
  for (const auto& ring : g.one_rings()) degree_sum += ring.size();
  EXPECT_EQ(degree_sum, 2 * g.edges().size());
}

TEST(Operators, SurfaceMeshAndPolyhedronGiveTheSameGeometry) {
  fixtures::Matrices m = fixtures::icosphere(2, 1.5);
  fixtures::Mesh sm = fixtures::to_mesh(m);
  fixtures::Polyhedron poly = fixtures::to_mesh<fixtures::Polyhedron>(m);
  Discrete_geometry a = Discrete_geometry::from_mesh(sm);
  Discrete_geometry b = Discrete_geometry::from_mesh(poly);
  EXPECT_NEAR(a.area(), b.area(), 1e-12);
  EXPECT_NEAR(a.volume(), b.volume(), 1e-12);
  EXPECT_NEAR(a.angle_defect().sum(), b.angle_defect().sum(), 1e-12);
}

namespace {
// The H1 metric M - lambda L_d of a sphere (SPD), the system the Sobolev priors factor.
SMF::Sparse_matrix h1_metric(int levels, double lambda) {
  const Discrete_geometry g = sphere_geometry(levels, 1.0);
  return SMF::Sparse_matrix(SMF::Sparse_matrix(g.mass().asDiagonal()) - lambda * g.cotangent_laplacian());
}
double relative_residual(const SMF::Sparse_matrix& A, const Vertex_matrix& X, const Vertex_matrix& B) {
  return (A * X - B).norm() / B.norm();
}
}  // namespace

TEST(SparseCholesky, SolvesAndRefactorsOnTheSamePatternAndOnANewOne) {
  const SMF::Sparse_matrix A = h1_metric(3, 0.01);
  const Vertex_matrix B = Vertex_matrix::Random(A.rows(), 3);
  SMF::internal::Sparse_cholesky solver;
  solver.compute(A);
  ASSERT_EQ(solver.info(), Eigen::Success);
  EXPECT_LT(relative_residual(A, solver.solve(B), B), 1e-12);
  // new values on the same pattern (the analysis is kept), then another mesh's pattern
  const SMF::Sparse_matrix stiffer = h1_metric(3, 0.5);
  solver.compute(stiffer);
  ASSERT_EQ(solver.info(), Eigen::Success);
  EXPECT_LT(relative_residual(stiffer, solver.solve(B), B), 1e-12);
  const SMF::Sparse_matrix finer = h1_metric(4, 0.01);
  const Vertex_matrix Bf = Vertex_matrix::Random(finer.rows(), 3);
  solver.compute(finer);
  ASSERT_EQ(solver.info(), Eigen::Success);
  EXPECT_LT(relative_residual(finer, solver.solve(Bf), Bf), 1e-12);
}

TEST(SparseCholesky, SolvesTheColumnsOfALargeSystemConcurrentlyAsASequentialSolveWould) {
  const SMF::Sparse_matrix A = h1_metric(5, 0.01);  // 10242 rows
  ASSERT_GE(A.rows(), SMF::internal::Sparse_cholesky::concurrent_columns_from);
  const Vertex_matrix B = Vertex_matrix::Random(A.rows(), 3);
  const SMF::internal::Sparse_cholesky solver(A);
  ASSERT_EQ(solver.info(), Eigen::Success);
  const Vertex_matrix X = solver.solve(B);
  EXPECT_LT(relative_residual(A, X, B), 1e-12);
  for (Eigen::Index c = 0; c < 3; ++c) {
    const Eigen::VectorXd column = solver.solve(Eigen::VectorXd(B.col(c)));
    EXPECT_TRUE(X.col(c) == column) << "column " << c << " differs from its own solve";
  }
}

TEST(SparseCholesky, KeepsTheOrderingThatPredictsFewerFlopsOnLargeSystems) {
  // two differently scaled copies of a 40962-vertex sphere's metric: above compare_orderings_from
  const SMF::Sparse_matrix A1 = h1_metric(6, 0.01);
  const Eigen::Vector2d scales(1, 3);
  const SMF::Sparse_matrix A =
      Eigen::kroneckerProduct(SMF::Sparse_matrix(Eigen::MatrixXd(scales.asDiagonal()).sparseView()), A1);
  ASSERT_GE(A.rows(), SMF::internal::Sparse_cholesky::compare_orderings_from);
  SMF::internal::Counted_ldlt<Eigen::AMDOrdering<int>> amd;
  amd.analyzePattern(A);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(A.rows());
  SMF::internal::Sparse_cholesky solver(A);
  ASSERT_EQ(solver.info(), Eigen::Success);
  EXPECT_LE(solver.predicted_flops(), amd.predicted_flops());
  const Eigen::VectorXd x = solver.solve(b);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-10);
#ifdef CGAL_LINKED_WITH_CHOLMOD
  // CHOLMOD's ordering is a valid permutation (the factorization with it solves), and the solver
  // keeps whichever of the two predicts fewer flops
  SMF::internal::Counted_ldlt<SMF::internal::Cholmod_ordering> nested;
  nested.compute(A);
  ASSERT_EQ(nested.info(), Eigen::Success);
  const Eigen::VectorXd y = nested.solve(b);
  EXPECT_LT((A * y - b).norm() / b.norm(), 1e-10);
  EXPECT_EQ(solver.uses_cholmod_ordering(), nested.predicted_flops() < amd.predicted_flops());
  EXPECT_DOUBLE_EQ(solver.predicted_flops(), std::min(nested.predicted_flops(), amd.predicted_flops()));
#endif
}

TEST(RestartedGmres, SolvesANonSymmetricSystemAcrossRestartsAndReportsItsResidual) {
  // I + a non-symmetric perturbation of norm <= 0.6 (Frobenius bounds it): GMRES converges, also
  // when restarted every 5
  std::srand(3);
  const Eigen::Index n = 120;
  const Eigen::MatrixXd E = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd S = Eigen::MatrixXd::Identity(n, n) + 0.6 * E / E.norm();
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n), exact = S.partialPivLu().solve(b);
  auto product = [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(S * v); };
  for (int restart : {5, 40}) {
    Eigen::VectorXd x;
    int products = 0;
    const double residual = SMF::internal::restarted_gmres(product, b, x, 1e-12, 1000, restart, &products);
    EXPECT_LE(residual, 1e-12) << restart;
    EXPECT_NEAR((b - S * x).norm() / b.norm(), residual, 1e-14) << restart;
    EXPECT_LT((x - exact).norm(), 1e-10 * exact.norm()) << restart;
    EXPECT_GT(products, 1);
    EXPECT_LT(products, 1000);
  }
  // out of budget: the residual says so; a singular operator (S v = 0) does not hang or fail
  Eigen::VectorXd x;
  EXPECT_GT(SMF::internal::restarted_gmres(product, b, x, 1e-12, 3), 1e-12);
  Eigen::VectorXd z;
  const double singular = SMF::internal::restarted_gmres(
      [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(0 * v); }, b, z, 1e-12, 50);
  EXPECT_DOUBLE_EQ(singular, 1.0);
  EXPECT_TRUE(z.allFinite());
}

TEST(BadInput, ExtractionRejectsWhatFlowsCannotUse) {
  using SMF::Invalid_input;
  fixtures::Mesh empty;
  EXPECT_THROW(Discrete_geometry::from_mesh(empty), Invalid_input);

  fixtures::Mesh quad;
  auto v0 = quad.add_vertex({0, 0, 0}), v1 = quad.add_vertex({1, 0, 0}),
       v2 = quad.add_vertex({1, 1, 0}), v3 = quad.add_vertex({0, 1, 0});
  quad.add_face(v0, v1, v2, v3);
  EXPECT_THROW(Discrete_geometry::from_mesh(quad), Invalid_input);

  fixtures::Mesh with_nan = fixtures::to_mesh(fixtures::icosphere(1));
  with_nan.point(*with_nan.vertices().begin()) = fixtures::Point(std::nan(""), 0, 0);
  EXPECT_THROW(Discrete_geometry::from_mesh(with_nan), Invalid_input);

  fixtures::Mesh with_inf = fixtures::to_mesh(fixtures::icosphere(1));
  with_inf.point(*with_inf.vertices().begin()) = fixtures::Point(HUGE_VAL, 0, 0);
  EXPECT_THROW(Discrete_geometry::from_mesh(with_inf), Invalid_input);

  fixtures::Mesh degenerate;
  auto a = degenerate.add_vertex({0, 0, 0}), b = degenerate.add_vertex({1, 0, 0}),
       c = degenerate.add_vertex({2, 0, 0});
  degenerate.add_face(a, b, c);
  EXPECT_THROW(Discrete_geometry::from_mesh(degenerate), Invalid_input);

  fixtures::Mesh open;
  auto p = open.add_vertex({0, 0, 0}), q = open.add_vertex({1, 0, 0}), r = open.add_vertex({0, 1, 0});
  open.add_face(p, q, r);
  EXPECT_NO_THROW(Discrete_geometry::from_mesh(open));
  SMF::Mesh_requirements closed;
  closed.closed = true;
  EXPECT_THROW(Discrete_geometry::from_mesh(open, closed), Invalid_input);

  SMF::Face_matrix bad_index(1, 3);
  bad_index << 0, 1, 5;
  EXPECT_THROW(Discrete_geometry(Vertex_matrix::Zero(3, 3), bad_index), Invalid_input);
}

TEST(BadInput, RobustnessMeshesGiveAClearErrorOrAValidGeometry) {
  const std::string dir = fixtures::shared_data("meshes/robustness");
  if (dir.empty()) GTEST_SKIP() << "../shared/data/meshes/robustness not present";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    fixtures::Mesh mesh;
    if (!CGAL::IO::read_polygon_mesh(entry.path().string(), mesh)) continue;  // reader refuses
    ++checked;
    try {
      Discrete_geometry g = Discrete_geometry::from_mesh(mesh);
      EXPECT_TRUE(std::isfinite(g.area())) << entry.path();
      EXPECT_TRUE(g.cotangent_laplacian().toDense().allFinite()) << entry.path();
    } catch (const SMF::Invalid_input& e) {
      EXPECT_GT(std::string(e.what()).size(), 10u);
    }
  }
  EXPECT_GT(checked, 5);
}
