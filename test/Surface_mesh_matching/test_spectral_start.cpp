// The spectral start: Laplace-Beltrami eigenpairs (generalized equation, M-orthonormality, the
// sphere's spectrum, refusal of several components), the functional-map start (identity
// recovered on a shuffled, moved copy; the orientation term keeps left on left on a
// mirror-symmetric shape) and its use by match_meshes on a strongly bent pose pair.
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/laplace_beltrami_eigenpairs.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>
#include <CGAL/Surface_mesh_matching/spectral_start.h>

#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <numeric>
#include <random>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using SMF::Vertex_matrix;

namespace {

// A shape whose only symmetry is the mirror x -> -x: an ellipsoid with two bumps in the
// plane x = 0 (which break the other reflections) and a pair of mirrored bumps. The
// icosphere's vertices are symmetric under x -> -x, so the mirror map is a vertex permutation.
fixtures::Matrices mirror_symmetric_shape(int levels) {
  fixtures::Matrices m = fixtures::icosphere(levels);
  auto bump = [](const Eigen::RowVector3d& p, const Eigen::RowVector3d& c, double h, double w) {
    return h * std::exp(-(p - c).squaredNorm() / (w * w));
  };
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::RowVector3d p = m.V.row(i);
    const double r = 1 + bump(p, {0, 0.8, 0.6}, 0.6, 0.45) + bump(p, {0, -0.7, -0.7}, 0.3, 0.5) +
                     bump(p, {0.8, -0.3, 0.5}, 0.35, 0.35) + bump(p, {-0.8, -0.3, 0.5}, 0.35, 0.35);
    m.V.row(i) = r * p;
  }
  m.V.col(0) *= 1.3;
  m.V.col(2) *= 0.8;
  return m;
}

// The mirror permutation: vertex i goes to the vertex at (-x, y, z).
std::vector<int> mirror_permutation(const Vertex_matrix& V) {
  std::vector<int> p(std::size_t(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    Eigen::RowVector3d q = V.row(i);
    q(0) = -q(0);
    Eigen::Index best;
    (V.rowwise() - q).rowwise().squaredNorm().minCoeff(&best);
    p[std::size_t(i)] = int(best);
  }
  return p;
}

// A copy with its vertices renumbered by a random permutation (perm[i] = new index of i),
// rigidly moved.
fixtures::Matrices shuffled(const fixtures::Matrices& m, std::vector<int>& perm, unsigned seed) {
  perm.resize(std::size_t(m.V.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  fixtures::Matrices out;
  out.V.resize(m.V.rows(), 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.V.row(perm[std::size_t(i)]) = m.V.row(i);
  out.F = m.F;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = perm[std::size_t(m.F(f, c))];
  out.V = fixtures::rigidly_moved(out.V, fixtures::rotation(70, {1, 2, 0.5}), {3, -1, 2});
  return out;
}

// Mean distance on the template between the preimage of S(x) and x, over the diagonal.
double mean_map_error(const SMF::Discrete_geometry& g, const std::vector<int>& S, const std::vector<int>& perm) {
  std::vector<int> inverse(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i) inverse[std::size_t(perm[i])] = int(i);
  double sum = 0;
  for (std::size_t x = 0; x < S.size(); ++x)
    sum += (g.positions().row(inverse[std::size_t(S[x])]) - g.positions().row(Eigen::Index(x))).norm();
  return sum / double(S.size()) / g.bounding_box_diagonal();
}

// Two separate spheres: a 162-vertex one and a 12-vertex one beside it.
fixtures::Matrices two_spheres() {
  const fixtures::Matrices a = fixtures::icosphere(2), b = fixtures::icosphere(0, 0.1, {3, 0, 0});
  fixtures::Matrices two;
  two.V.resize(a.V.rows() + b.V.rows(), 3);
  two.V << a.V, b.V;
  two.F.resize(a.F.rows() + b.F.rows(), 3);
  two.F << a.F, (b.F.array() + int(a.V.rows())).matrix();
  return two;
}

}  // namespace

TEST(LaplaceBeltramiEigenpairs, SolveTheGeneralizedProblemWithAnMOrthonormalBasis) {
  const fixtures::Matrices m = mirror_symmetric_shape(3);
  const SMF::Discrete_geometry g(m.V, m.F);
  const SMF::Eigenpairs e = SMF::laplace_beltrami_eigenpairs(g, 30);
  ASSERT_TRUE(e.converged);
  ASSERT_EQ(e.values.size(), 30);
  const Eigen::MatrixXd& Phi = e.vectors;
  const SMF::Sparse_matrix L = -g.cotangent_laplacian();
  const Eigen::MatrixXd residual = L * Phi - g.mass().asDiagonal() * Phi * e.values.asDiagonal();
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-8 * (1 + e.values.maxCoeff()));
  const Eigen::MatrixXd gram = Phi.transpose() * g.mass().asDiagonal() * Phi;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(e.values(0), 0.0, 1e-8 * e.values(1));
  for (Eigen::Index j = 1; j < 30; ++j) EXPECT_GE(e.values(j), e.values(j - 1) - 1e-12);
  // phi_1 is constant
  EXPECT_LT((Phi.col(0).array() - Phi(0, 0)).abs().maxCoeff(), 1e-6 * std::abs(Phi(0, 0)));
}

TEST(LaplaceBeltramiEigenpairs, SphereHasEigenvalueTwoOverRSquaredThreeTimes) {
  const double r = 2.5;
  const fixtures::Matrices m = fixtures::icosphere(4, r);  // 2562 vertices
  const SMF::Eigenpairs e = SMF::laplace_beltrami_eigenpairs(SMF::Discrete_geometry(m.V, m.F), 10);
  ASSERT_TRUE(e.converged);
  for (int j = 1; j <= 3; ++j) EXPECT_NEAR(e.values(j), 2 / (r * r), 0.01 * 2 / (r * r)) << j;
  // the next eigenvalue, l = 2: 6 / r^2, five times
  for (int j = 4; j <= 8; ++j) EXPECT_NEAR(e.values(j), 6 / (r * r), 0.02 * 6 / (r * r)) << j;
}

TEST(LaplaceBeltramiEigenpairs, RefusesSeveralComponentsAndBadCounts) {
  const fixtures::Matrices two = two_spheres(), a = fixtures::icosphere(2);
  const SMF::Discrete_geometry g(two.V, two.F);
  try {
    SMF::laplace_beltrami_eigenpairs(g, 5);
    FAIL() << "two components accepted";
  } catch (const SMF::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("2 connected components"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smallest has 12 vertices"), std::string::npos) << e.what();
  }
  const SMF::Discrete_geometry one(a.V, a.F);
  EXPECT_THROW(SMF::laplace_beltrami_eigenpairs(one, 0), SMF::Invalid_input);
  EXPECT_THROW(SMF::laplace_beltrami_eigenpairs(one, int(a.V.rows())), SMF::Invalid_input);
  EXPECT_THROW(SMM::spectral_start(g, one), SMF::Invalid_input);
  // an iteration cap reached is reported, not a hang
  SMF::Eigenpairs_options capped;
  capped.max_iterations = 1;
  capped.tolerance = 1e-300;
  EXPECT_FALSE(SMF::laplace_beltrami_eigenpairs(one, 40, capped).converged);
}

TEST(SpectralStart, RecoversTheIdentityOnAShuffledMovedCopy) {
  const fixtures::Matrices m = mirror_symmetric_shape(3);  // 642 vertices
  std::vector<int> perm;
  const fixtures::Matrices copy = shuffled(m, perm, 7);
  const SMF::Discrete_geometry X(m.V, m.F), Y(copy.V, copy.F);
  const SMM::Spectral_start s = SMM::spectral_start(X, Y);
  ASSERT_EQ(s.target_vertex.size(), std::size_t(m.V.rows()));
  std::size_t exact = 0;
  for (std::size_t x = 0; x < perm.size(); ++x) exact += s.target_vertex[x] == perm[x];
  EXPECT_GT(double(exact) / double(perm.size()), 0.9);
  EXPECT_LT(mean_map_error(X, s.target_vertex, perm), 0.01);
}

TEST(SpectralStart, OrientationTermKeepsLeftOnLeft) {
  const fixtures::Matrices m = mirror_symmetric_shape(3);
  std::vector<int> perm;
  const fixtures::Matrices copy = shuffled(m, perm, 11);
  const SMF::Discrete_geometry X(m.V, m.F), Y(copy.V, copy.F);
  // The test is meaningful: the mirror map, a near-perfect isometry, is a vertex permutation
  // whose error would be large (the shape is wide in x).
  const std::vector<int> mirror = mirror_permutation(m.V);
  std::vector<int> mirrored_truth(perm.size());
  for (std::size_t x = 0; x < perm.size(); ++x) mirrored_truth[x] = perm[std::size_t(mirror[x])];
  EXPECT_GT(mean_map_error(X, mirrored_truth, perm), 0.1);

  // The orientation cost tells the two maps apart where the descriptors cannot: evaluated on
  // the functional maps of the true and of the mirrored pointwise map.
  const SMF::Eigenpairs ex = SMF::laplace_beltrami_eigenpairs(X, 20), ey = SMF::laplace_beltrami_eigenpairs(Y, 20);
  const Eigen::MatrixXd C_true = SMM::internal::functional_map_of(perm, ex.vectors, X.mass(), ey.vectors, 20);
  const Eigen::MatrixXd C_mirror = SMM::internal::functional_map_of(mirrored_truth, ex.vectors, X.mass(), ey.vectors, 20);
  const Eigen::MatrixXd DX = SMM::internal::wave_kernel_signatures(ex.values, ex.vectors, X.mass(), 20, 7);
  const Eigen::MatrixXd DY = SMM::internal::wave_kernel_signatures(ey.values, ey.vectors, Y.mass(), 20, 7);
  const auto gx = SMM::internal::face_gradients(X), gy = SMM::internal::face_gradients(Y);
  const Eigen::MatrixXd mx = SMM::internal::face_means(X.faces(), ex.vectors), my = SMM::internal::face_means(Y.faces(), ey.vectors);
  double cost_true = 0, cost_mirror = 0, descriptor_true = 0, descriptor_mirror = 0;
  for (Eigen::Index t = 0; t < DX.cols(); t += 4) {
    const Eigen::MatrixXd OX = SMM::internal::orientation_operator(X, gx, ex.vectors, mx, DX.col(t));
    const Eigen::MatrixXd OY = SMM::internal::orientation_operator(Y, gy, ey.vectors, my, DY.col(t));
    cost_true += (C_true * OY - OX * C_true).squaredNorm();
    cost_mirror += (C_mirror * OY - OX * C_mirror).squaredNorm();
    const Eigen::VectorXd a = ey.vectors.transpose() * Y.mass().asDiagonal() * DY.col(t);
    const Eigen::VectorXd b = ex.vectors.transpose() * X.mass().asDiagonal() * DX.col(t);
    descriptor_true += (C_true * a - b).squaredNorm();
    descriptor_mirror += (C_mirror * a - b).squaredNorm();
  }
  EXPECT_GT(cost_mirror, 20 * cost_true);
  EXPECT_LT(descriptor_mirror, 5 * descriptor_true + 1e-6);  // the descriptors alone do not see it

  // The start keeps left on left with the orientation term, and lands mirrored without it
  // (WKS and the other commutativity terms are blind to the reflection).
  SMM::Spectral_start_options no_orientation;
  no_orientation.w_or = 0;
  for (unsigned seed : {11u, 12u}) {
    std::vector<int> p;
    const fixtures::Matrices c = shuffled(m, p, seed);
    const SMF::Discrete_geometry Yc(c.V, c.F);
    EXPECT_LT(mean_map_error(X, SMM::spectral_start(X, Yc).target_vertex, p), 0.01) << seed;
    EXPECT_GT(mean_map_error(X, SMM::spectral_start(X, Yc, no_orientation).target_vertex, p), 0.1) << seed;
  }
}

TEST(SpectralStart, MatchFromTheSpectralStartEndsCloserOnAStronglyBentPosePair) {
  // CGAL's armadillo resampled to about 2K vertices, both elbows and a knee bent 80-90 degrees
  // (the benchmark's armadillo-strong bends), the target remeshed and reordered.
  const std::string path = fixtures::cgal_sample_mesh("armadillo.off");
  if (path.empty()) GTEST_SKIP() << "CGAL's sample meshes (libcgal-demo) are not installed";
  fixtures::Mesh mesh;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
  const double diagonal0 = SMF::Discrete_geometry::from_mesh(mesh).bounding_box_diagonal();
  SMM::resample(mesh, 0.025 * diagonal0);
  const Eigen::Vector3d down_z(0, 0, -1), down_y(0, -1, 0), x(1, 0, 0);
  SMM::Pose_pair_options pose;
  pose.remesh_edge_length = 0.027;
  const SMM::Pose_pair<fixtures::Mesh> pair = SMM::make_pose_pair(
      mesh,
      {SMM::Joint_bend{{-52, 65, -20}, down_z, 90}, SMM::Joint_bend{{52, 65, -15}, down_z, -90},
       SMM::Joint_bend{{-32, -25, 11}, down_y, 80, x}},
      pose);
  const Vertex_matrix truth = SMF::Discrete_geometry::from_mesh(pair.ground_truth).positions();
  const double diagonal = SMF::Discrete_geometry::from_mesh(pair.target).bounding_box_diagonal();
  // The start alone: its vertex map is already closer to the truth than the bent template.
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(mesh);
  auto rms_of = [&](const Vertex_matrix& X) { return std::sqrt((X - truth).rowwise().squaredNorm().mean()) / diagonal; };
  const double rms_start = rms_of(SMM::spectral_start_positions(rest, SMF::Discrete_geometry::from_mesh(pair.target),
                                                                SMM::Matching_options()));
  EXPECT_LT(rms_start, 0.5 * rms_of(rest.positions())) << "start " << rms_start;
  auto rms_after = [&](SMM::Matching_initialization init, SMM::Matching_result& r) {
    fixtures::Mesh m = mesh;
    SMM::Matching_options options;
    options.levels = 1;
    options.iterations_per_stage = 100;
    options.initialization = init;
    options.compare_starts = false;  // the start itself is judged here
    SMF::Quasi_rigid_prior prior;
    r = SMM::match_meshes(m, pair.target, prior, options);
    const Vertex_matrix X = SMF::Discrete_geometry::from_mesh(m).positions();
    return std::sqrt((X - truth).rowwise().squaredNorm().mean()) / diagonal;
  };
  SMM::Matching_result plain, spectral;
  const double rms_plain = rms_after(SMM::Matching_initialization::plain, plain);
  const double rms_spectral = rms_after(SMM::Matching_initialization::spectral, spectral);
  EXPECT_EQ(plain.initialization_used, SMM::Matching_initialization::plain);
  EXPECT_EQ(spectral.initialization_used, SMM::Matching_initialization::spectral);
  EXPECT_GT(spectral.spectral_seconds, 0);
  // measured: the start alone 1.08% of the diagonal; the match 3.61% from the plain start, 1.14% from the spectral start
  EXPECT_LT(rms_spectral, 0.5 * rms_plain) << "plain " << rms_plain << ", spectral " << rms_spectral;
  EXPECT_LT(rms_spectral, 1.25 * rms_start) << "the flows lose what the start found";
}

TEST(SpectralStart, BothComparedStartsTakeTheSpectralBudgetPerStage) {
  const fixtures::Matrices m = mirror_symmetric_shape(2);
  std::vector<int> perm;
  fixtures::Matrices moved = shuffled(m, perm, 3);
  moved.V.col(1) *= 1.1;  // a little stretched, so that every stage has somewhere to go
  const fixtures::Mesh target = fixtures::to_mesh(moved);
  auto iterations_with = [&](int spectral_budget, SMM::Matching_initialization init) {
    fixtures::Mesh template_mesh = fixtures::to_mesh(m);
    SMM::Matching_options options;
    options.levels = 1;
    options.initialization = init;
    options.iterations_per_stage = 300;
    options.spectral_iterations_per_stage = spectral_budget;
    options.implicit_iterations = 0;
    SMF::Quasi_rigid_prior prior;
    const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior, options);
    EXPECT_TRUE(r.ok()) << SMF::to_string(r.status);
    return r.iterations;
  };
  const int stages = int(SMM::Matching_options().stages.size());
  const int plain = iterations_with(3, SMM::Matching_initialization::plain);
  EXPECT_GT(plain, 3 * stages) << "the plain start keeps iterations_per_stage";
  // whichever start is kept, its stages had 3 steps each at most
  EXPECT_LE(iterations_with(3, SMM::Matching_initialization::spectral), 3 * stages);
}

TEST(SpectralStart, MeshesItCannotTakeFallBackToThePlainStartAndBadSettingsAreRefused) {
  const fixtures::Matrices two = two_spheres();
  fixtures::Mesh template_mesh = fixtures::to_mesh(two), target = fixtures::to_mesh(two);
  SMM::Matching_options options;
  options.levels = 1;
  options.iterations_per_stage = 20;
  options.initialization = SMM::Matching_initialization::spectral;
  SMF::Quasi_rigid_prior prior;
  const SMM::Matching_result r = SMM::match_meshes(template_mesh, target, prior, options);
  EXPECT_FALSE(r.failed());
  EXPECT_EQ(r.initialization_used, SMM::Matching_initialization::plain);
  EXPECT_NE(r.spectral_start_failure.find("2 connected components"), std::string::npos) << r.spectral_start_failure;
  SMM::Matching_options bad = options;
  bad.spectral_vertices = 3;
  EXPECT_THROW(SMM::match_meshes(template_mesh, target, prior, bad), SMF::Invalid_input);
  bad = options;
  bad.spectral.zoomout_step = 0;
  EXPECT_THROW(SMM::match_meshes(template_mesh, target, prior, bad), SMF::Invalid_input);
}
