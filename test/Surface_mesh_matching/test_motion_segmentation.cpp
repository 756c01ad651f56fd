// Parts from a motion: the near-rigid pieces of a bent rod found without labels (exactly, and
// from noisy images), one part for a rigid motion, the articulated pose fitted to the parts
// (exact for a rigid motion, near the truth for a bend), and bad input refused; parts by
// thickness (CGAL's SDF segmentation) connected, large enough and numbered largest first.
#include <CGAL/Surface_mesh_flows/sdf_part_labels.h>
#include <CGAL/Surface_mesh_matching/fit_part_motions.h>
#include <CGAL/Surface_mesh_matching/motion_segmentation.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using SMF::Vertex_matrix;

namespace {

// A rod (icosphere stretched to 3 x 0.5 x 0.5) bent 60 degrees at x = 1.
struct Bent_rod {
  fixtures::Mesh mesh;
  SMM::Pose_pair<fixtures::Mesh> pair;
  Bent_rod() {
    fixtures::Matrices m = fixtures::icosphere(4);
    m.V.col(0) *= 3;
    m.V.col(1) *= 0.5;
    m.V.col(2) *= 0.5;
    mesh = fixtures::to_mesh(m);
    SMM::Pose_pair_options pose;
    pose.seed = 0;
    pair = SMM::make_pose_pair(mesh, {SMM::Joint_bend{{1, 0, 0}, {1, 0, 0}, 60, Eigen::Vector3d(0, 0, 1)}}, pose);
  }
};

// Share of vertices on which two labellings agree, each label of `found` read as the true label
// most of its vertices carry.
double agreement(const std::vector<int>& found, const std::vector<int>& truth) {
  std::map<int, std::map<int, int>> votes;
  for (std::size_t i = 0; i < found.size(); ++i) ++votes[found[i]][truth[i]];
  int agreeing = 0;
  for (const auto& [label, counts] : votes) {
    int best = 0;
    for (const auto& [t, n] : counts) best = std::max(best, n);
    agreeing += best;
  }
  return double(agreeing) / double(found.size());
}

int parts_of(const std::vector<int>& labels) { return *std::max_element(labels.begin(), labels.end()) + 1; }

}  // namespace

TEST(MotionSegmentation, FindsTheTwoPartsOfABentRodExactlyAndFromNoisyImages) {
  const Bent_rod rod;
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(rod.mesh);
  const Vertex_matrix truth = SMF::Discrete_geometry::from_mesh(rod.pair.ground_truth).positions();
  const std::vector<int> exact = SMM::motion_segmentation(rest, truth);
  EXPECT_EQ(parts_of(exact), 2);
  EXPECT_GT(agreement(exact, rod.pair.labels), 0.95);
  // images scattered by 1% of the diagonal per coordinate, as a spectral start's are
  std::mt19937 random(7);
  std::normal_distribution<double> scatter(0, 0.01 * rest.bounding_box_diagonal());
  Vertex_matrix noisy = truth;
  for (Eigen::Index i = 0; i < noisy.rows(); ++i)
    for (int c = 0; c < 3; ++c) noisy(i, c) += scatter(random);
  const std::vector<int> found = SMM::motion_segmentation(rest, noisy);
  EXPECT_EQ(parts_of(found), 2);
  EXPECT_GT(agreement(found, rod.pair.labels), 0.9);
  // the pose fitted to those parts is nearer the truth than the images are
  const Vertex_matrix fitted = SMM::fit_part_motions(rest, SMF::Part_segmentation(rest, found), noisy);
  auto rms = [&](const Vertex_matrix& X) { return std::sqrt((X - truth).rowwise().squaredNorm().mean()); };
  EXPECT_LT(rms(fitted), 0.5 * rms(noisy)) << "fitted " << rms(fitted) << ", images " << rms(noisy);
}

TEST(MotionSegmentation, ARigidMotionIsOnePartAndItsFittedPoseIsExact) {
  const Bent_rod rod;
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(rod.mesh);
  const Vertex_matrix moved =
      fixtures::rigidly_moved(rest.positions(), fixtures::rotation(40, {1, 2, 3}), Eigen::RowVector3d(0.5, -1, 2));
  const std::vector<int> labels = SMM::motion_segmentation(rest, moved);
  EXPECT_EQ(parts_of(labels), 1);
  const Vertex_matrix fitted = SMM::fit_part_motions(rest, SMF::Part_segmentation(rest, labels), moved);
  EXPECT_LT((fitted - moved).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(MotionSegmentation, RefusesBadImagesAndSettings) {
  const Bent_rod rod;
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(rod.mesh);
  const Vertex_matrix& X = rest.positions();
  EXPECT_THROW(SMM::motion_segmentation(rest, X.topRows(X.rows() - 1)), SMF::Invalid_input);
  Vertex_matrix with_nan = X;
  with_nan(3, 1) = std::nan("");
  EXPECT_THROW(SMM::motion_segmentation(rest, with_nan), SMF::Invalid_input);
  for (auto bad : {+[](SMM::Motion_segmentation_options& o) { o.tolerance = 0; },
                   +[](SMM::Motion_segmentation_options& o) { o.neighbourhood_radius = -1; },
                   +[](SMM::Motion_segmentation_options& o) { o.minimum_part_area = 1; },
                   +[](SMM::Motion_segmentation_options& o) { o.rounds = 0; }}) {
    SMM::Motion_segmentation_options options;
    bad(options);
    EXPECT_THROW(SMM::motion_segmentation(rest, X, options), SMF::Invalid_input);
  }
  const SMF::Part_segmentation one_part(rest, std::vector<int>(std::size_t(X.rows()), 0));
  EXPECT_THROW(SMM::fit_part_motions(rest, one_part, X.topRows(4)), SMF::Invalid_input);
}

TEST(SdfPartLabels, PartsAreConnectedLargeEnoughAndNumberedLargestFirst) {
  const std::string path = fixtures::cgal_sample_mesh("elephant.off");
  if (path.empty()) GTEST_SKIP() << "CGAL's sample meshes (libcgal-demo) are not installed";
  fixtures::Mesh mesh;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
  const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(mesh);
  SMF::Sdf_part_labels_options options;
  const std::vector<int> labels = SMF::sdf_part_labels(g, options);
  const int K = parts_of(labels);
  EXPECT_GE(K, 3) << "an elephant's trunk, legs and body differ in thickness";
  // connected: splitting changes nothing; large enough; numbered by decreasing size
  EXPECT_EQ(SMF::split_disconnected_parts(g, labels), labels);
  std::vector<double> area(std::size_t(K), 0);
  std::vector<int> size(std::size_t(K), 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    area[std::size_t(labels[i])] += g.mass()(Eigen::Index(i));
    ++size[std::size_t(labels[i])];
  }
  for (int k = 0; k < K; ++k) {
    EXPECT_GE(area[std::size_t(k)], options.minimum_part_area * g.area()) << "part " << k;
    if (k > 0) EXPECT_LE(size[std::size_t(k)], size[std::size_t(k - 1)]);
  }
  // the articulated prior accepts them as they are
  EXPECT_NO_THROW(SMF::Part_segmentation(g, labels));
  options.clusters = 0;
  EXPECT_THROW(SMF::sdf_part_labels(g, options), SMF::Invalid_input);
}
