// Pose pairs: joint bends by ARAP, part labels, remeshing, cropping and reordering.
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include "test_fixtures.h"

#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/helpers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace SMM = CGAL::Surface_mesh_matching;
using fixtures::Mesh;
using fixtures::Point;
using Eigen::Vector3d;

namespace {

/// A closed tube of radius `radius` (scaled by `thickness` along z) around a polyline in the
/// xy-plane, with hemispherical caps; rings of `segments` vertices about 0.2 apart.
Mesh tube(const std::vector<Eigen::Vector2d>& centre, double radius = 1, double thickness = 1,
          int segments = 32) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> faces;
  auto ring = [&](const Vector3d& c, const Vector3d& n, double r) {
    for (int k = 0; k < segments; ++k) {
      const double t = 2 * M_PI * k / segments;
      const Vector3d p = c + r * (std::cos(t) * n + thickness * std::sin(t) * Vector3d::UnitZ());
      points.emplace_back(p.x(), p.y(), p.z());
    }
  };
  const int last = int(centre.size()) - 1, cap_rings = 7;
  auto frame = [&](int i, Vector3d& c, Vector3d& t, Vector3d& n) {
    const Eigen::Vector2d d = centre[std::min(i + 1, last)] - centre[std::max(i - 1, 0)];
    c = Vector3d(centre[i].x(), centre[i].y(), 0);
    t = Vector3d(d.x(), d.y(), 0).normalized();
    n = Vector3d(-t.y(), t.x(), 0);
  };
  Vector3d c, t, n;
  frame(0, c, t, n);
  points.emplace_back(c.x() - radius * t.x(), c.y() - radius * t.y(), 0);  // first pole
  for (int j = 1; j < cap_rings; ++j) {
    const double a = M_PI / 2 * j / cap_rings;
    ring(c - radius * std::cos(a) * t, n, radius * std::sin(a));
  }
  for (int i = 0; i <= last; ++i) {
    frame(i, c, t, n);
    ring(c, n, radius);
  }
  for (int j = cap_rings - 1; j >= 1; --j) {
    const double a = M_PI / 2 * j / cap_rings;
    ring(c + radius * std::cos(a) * t, n, radius * std::sin(a));
  }
  points.emplace_back(c.x() + radius * t.x(), c.y() + radius * t.y(), 0);  // last pole
  const std::size_t rings = (points.size() - 2) / segments, end_pole = points.size() - 1;
  auto at = [&](std::size_t r, int k) { return 1 + r * segments + std::size_t(k % segments); };
  for (int k = 0; k < segments; ++k) {
    faces.push_back({0, at(0, k + 1), at(0, k)});
    for (std::size_t r = 0; r + 1 < rings; ++r) {
      faces.push_back({at(r, k), at(r, k + 1), at(r + 1, k + 1)});
      faces.push_back({at(r, k), at(r + 1, k + 1), at(r + 1, k)});
    }
    faces.push_back({at(rings - 1, k), at(rings - 1, k + 1), end_pole});
  }
  Mesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh);
  return mesh;
}

/// A straight tube along x from -3 to 3 (with caps: x in [-4, 4]).
Mesh capsule(double thickness = 1) {
  std::vector<Eigen::Vector2d> centre;
  for (int i = 0; i <= 30; ++i) centre.emplace_back(-3 + 0.2 * i, 0);
  return tube(centre, 1, thickness);
}

/// A horseshoe: two parallel legs along +x (at y = -2 and y = 2, x in [0, 3]) joined by a
/// half circle about the origin on the -x side.
Mesh horseshoe() {
  std::vector<Eigen::Vector2d> centre;
  for (int i = 15; i > 0; --i) centre.emplace_back(0.2 * i, -2);
  for (int i = 0; i <= 30; ++i) {
    const double a = -M_PI / 2 - M_PI * i / 30;
    centre.emplace_back(2 * std::cos(a), 2 * std::sin(a));
  }
  for (int i = 1; i <= 15; ++i) centre.emplace_back(0.2 * i, 2);
  return tube(centre);
}

std::vector<Vector3d> positions(const Mesh& mesh) {
  std::vector<Vector3d> x;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    x.emplace_back(p.x(), p.y(), p.z());
  }
  return x;
}

double diagonal(const Mesh& mesh) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(mesh);
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

Eigen::Isometry3d rotation_about(const Vector3d& point, const Vector3d& axis, double degrees) {
  return Eigen::Translation3d(point) * Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()) *
         Eigen::Translation3d(-point);
}

/// Mean and maximum over the edges with a vertex in `selected` of |l' - l| / l.
std::pair<double, double> relative_edge_change(const Mesh& before, const std::vector<Vector3d>& after,
                                               const std::function<bool(std::size_t)>& selected) {
  const std::vector<Vector3d> x = positions(before);
  double sum = 0, max = 0;
  int count = 0;
  for (auto e : before.edges()) {
    const std::size_t a = before.source(before.halfedge(e)), b = before.target(before.halfedge(e));
    if (!selected(a) && !selected(b)) continue;
    const double l = (x[a] - x[b]).norm(), change = std::abs((after[a] - after[b]).norm() - l) / l;
    sum += change;
    max = std::max(max, change);
    ++count;
  }
  return {sum / count, max};
}

/// Runs `f` and checks that it throws Invalid_input with `words` in the message.
template <class F>
void expect_invalid(F&& f, const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one about '" << words << "'";
  } catch (const SMM::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PosePair, BendRotatesTheHandleRigidlyAndKeepsTheRestFixed) {
  const Mesh mesh = capsule();
  const double diag = diagonal(mesh);
  SMM::Pose_pair_options options;
  options.band_width = 0.1;
  const double half = options.band_width * diag / 2;
  const SMM::Joint_bend bend = SMM::Joint_bend{{1, 0, 0}, {2, 0, 0}, 40, Vector3d::UnitZ()};
  const Mesh posed = SMM::bend_mesh(mesh, {bend}, options);

  ASSERT_EQ(posed.number_of_vertices(), mesh.number_of_vertices());
  ASSERT_EQ(posed.number_of_faces(), mesh.number_of_faces());
  for (auto f : mesh.faces()) {
    auto a = CGAL::vertices_around_face(mesh.halfedge(f), mesh).begin();
    for (auto v : CGAL::vertices_around_face(posed.halfedge(f), posed)) EXPECT_EQ(v, *a++);
  }
  const std::vector<Vector3d> x = positions(mesh), y = positions(posed);
  const Eigen::Isometry3d rigid = rotation_about(bend.point, *bend.axis, bend.degrees);
  int handle = 0, fixed = 0, moved_band = 0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    const double s = x[v].x() - 1;
    if (s >= half) {
      EXPECT_LT((y[v] - rigid * x[v]).norm(), 1e-6 * diag) << "handle vertex " << v;
      ++handle;
    } else if (s <= -half) {
      EXPECT_EQ(y[v], x[v]) << "fixed vertex " << v;
      ++fixed;
    } else {
      moved_band += (y[v] - x[v]).norm() > 1e-3 * diag;
    }
  }
  EXPECT_GT(handle, 300);
  EXPECT_GT(fixed, 500);
  EXPECT_GT(moved_band, 50);

  const std::vector<int> labels = SMM::part_labels(mesh, {bend}, options);
  ASSERT_EQ(labels.size(), x.size());
  for (std::size_t v = 0; v < x.size(); ++v) EXPECT_EQ(labels[v], x[v].x() >= 1 ? 1 : 0) << v;
}

TEST(PosePair, ArapSpreadsTheBendOverTheBand) {
  const Mesh mesh = capsule();
  SMM::Pose_pair_options options;
  options.band_width = 0.2;
  const double half = options.band_width * diagonal(mesh) / 2;
  const SMM::Joint_bend bend = SMM::Joint_bend{{0, 0, 0}, {1, 0, 0}, 30, Vector3d::UnitZ()};
  const std::vector<Vector3d> x = positions(mesh), arap = positions(SMM::bend_mesh(mesh, {bend}, options));
  // The same handle rotation with the band left in place.
  std::vector<Vector3d> rigid_handle = x;
  const Eigen::Isometry3d rigid = rotation_about(bend.point, *bend.axis, bend.degrees);
  for (Vector3d& p : rigid_handle)
    if (p.x() >= half) p = rigid * p;
  auto in_band = [&](std::size_t v) { return std::abs(x[v].x()) < half; };
  const auto [arap_mean, arap_max] = relative_edge_change(mesh, arap, in_band);
  const auto [rigid_mean, rigid_max] = relative_edge_change(mesh, rigid_handle, in_band);
  EXPECT_LT(arap_mean, 0.1);  // the outside of the bend must stretch by about 30%
  EXPECT_LT(arap_max, 0.5 * rigid_max) << arap_max << " vs " << rigid_max;
  EXPECT_LT(arap_max, 0.5);
}

TEST(PosePair, ChainedBendsComposeAndLabelAChain) {
  const Mesh mesh = capsule();
  SMM::Pose_pair_options options;
  options.band_width = 0.1;
  const double diag = diagonal(mesh), half = options.band_width * diag / 2;
  const SMM::Joint_bend base = SMM::Joint_bend{{-1, 0, 0}, {1, 0, 0}, 30, Vector3d::UnitZ()};
  const SMM::Joint_bend tip = SMM::Joint_bend{{2, 0, 0}, {1, 0, 0}, -50, Vector3d::UnitY()};
  const std::vector<Vector3d> x = positions(mesh), y = positions(SMM::bend_mesh(mesh, {base, tip}, options));
  // The tip's joint moves with the base's handle: its axis too.
  const Eigen::Isometry3d first = rotation_about(base.point, *base.axis, base.degrees);
  const Eigen::Isometry3d second =
      rotation_about(first * tip.point, first.linear() * *tip.axis, tip.degrees);
  for (std::size_t v = 0; v < x.size(); ++v) {
    if (x[v].x() >= 2 + half) EXPECT_LT((y[v] - second * first * x[v]).norm(), 1e-6 * diag) << v;
    if (x[v].x() >= -1 + half && x[v].x() <= 2 - half)
      EXPECT_LT((y[v] - first * x[v]).norm(), 1e-6 * diag) << v;
    if (x[v].x() <= -1 - half) EXPECT_EQ(y[v], x[v]) << v;
  }
  const std::vector<int> labels = SMM::part_labels(mesh, {base, tip}, options);
  const std::vector<int> reversed = SMM::part_labels(mesh, {tip, base}, options);
  for (std::size_t v = 0; v < x.size(); ++v) {
    const int expected = x[v].x() >= 2 ? 2 : x[v].x() >= -1 ? 1 : 0;
    EXPECT_EQ(labels[v], expected) << v;
    EXPECT_EQ(reversed[v], expected == 0 ? 0 : 3 - expected) << v;
  }
}

TEST(PosePair, DefaultAxisIsTheWidestDirectionOfTheCrossSection) {
  const Mesh flat = capsule(0.5);  // cross-section 2 wide along y, 1 along z
  const SMM::Joint_bend bend = SMM::Joint_bend{{1, 0, 0}, {1, 0.2, 0}, 45};
  const std::vector<SMM::Joint_bend> resolved = SMM::resolve_bends(flat, {bend});
  ASSERT_EQ(resolved.size(), 1u);
  ASSERT_TRUE(resolved[0].axis.has_value());
  EXPECT_NEAR(resolved[0].normal.norm(), 1, 1e-12);
  EXPECT_NEAR(resolved[0].axis->dot(resolved[0].normal), 0, 1e-12);
  EXPECT_GT(std::abs(resolved[0].axis->dot(Vector3d(-0.2, 1, 0).normalized())), 0.99);

  const double diag = diagonal(flat), half = SMM::Pose_pair_options().band_width * diag / 2;
  const std::vector<Vector3d> x = positions(flat), y = positions(SMM::bend_mesh(flat, {bend}));
  const Eigen::Isometry3d rigid = rotation_about(bend.point, *resolved[0].axis, bend.degrees);
  for (std::size_t v = 0; v < x.size(); ++v)
    if ((x[v] - bend.point).dot(resolved[0].normal) >= half)
      EXPECT_LT((y[v] - rigid * x[v]).norm(), 1e-6 * diag) << v;
}

TEST(PosePair, ThePlaneMovesOnlyThePartNearItsPoint) {
  const Mesh mesh = horseshoe();  // the plane x = 1.5 cuts both legs
  const SMM::Joint_bend bend = SMM::Joint_bend{{1.5, 2, 0}, {1, 0, 0}, 60, Vector3d::UnitZ()};
  const std::vector<Vector3d> x = positions(mesh), y = positions(SMM::bend_mesh(mesh, {bend}));
  const std::vector<int> labels = SMM::part_labels(mesh, {bend});
  int near_leg = 0, far_leg = 0;
  for (std::size_t v = 0; v < x.size(); ++v) {
    if (x[v].x() < 1.5) continue;
    if (x[v].y() > 0) {
      EXPECT_EQ(labels[v], 1) << v;
      ++near_leg;
    } else {
      EXPECT_EQ(labels[v], 0) << v;
      EXPECT_EQ(y[v], x[v]) << v;
      ++far_leg;
    }
  }
  EXPECT_GT(near_leg, 200);
  EXPECT_EQ(near_leg, far_leg);
}

TEST(PosePair, ResampleChangesTheSamplingAndKeepsTheSurface) {
  const Mesh mesh = capsule();
  Mesh resampled = mesh;
  SMM::resample(resampled, 0.35);
  EXPECT_FALSE(resampled.has_garbage());  // indices 0..n-1, as the other functions need
  EXPECT_TRUE(CGAL::is_closed(resampled));
  EXPECT_TRUE(CGAL::is_triangle_mesh(resampled));
  const double ratio = double(resampled.number_of_vertices()) / mesh.number_of_vertices();
  EXPECT_LT(ratio, 0.8);
  EXPECT_GT(ratio, 0.2);
  const double hausdorff = CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<
      CGAL::Sequential_tag>(mesh, resampled, 1e-4 * diagonal(mesh));
  EXPECT_LT(hausdorff, 0.01 * diagonal(mesh));
  EXPECT_GT(hausdorff, 0);
}

TEST(PosePair, CropRemovesTheRegionAndOpensTheMesh) {
  const Mesh mesh = capsule();
  for (const SMM::Crop_region& region :
       {SMM::Crop_region::ball({4, 0, 0}, 1.5), SMM::Crop_region::half_space({0, 0.5, 0}, {0, 1, 0})}) {
    Mesh cropped = mesh;
    SMM::crop(cropped, region);
    EXPECT_FALSE(CGAL::is_closed(cropped));
    std::size_t outside = 0;
    for (const Vector3d& p : positions(mesh)) outside += !region.contains(p);
    const std::vector<Vector3d> kept = positions(cropped);
    EXPECT_LT(kept.size(), mesh.number_of_vertices());
    EXPECT_GT(kept.size(), outside * 9 / 10);  // only faces touching the region go
    for (const Vector3d& p : kept) EXPECT_FALSE(region.contains(p)) << p.transpose();
  }
}

TEST(PosePair, TheTargetIsReorderedResampledAndCropped) {
  const Mesh mesh = capsule();
  const std::vector<SMM::Joint_bend> bends = {SMM::Joint_bend{{1, 0, 0}, {1, 0, 0}, 30}};
  SMM::Pose_pair_options options;
  std::vector<std::string> stages;
  const SMM::Pose_pair<Mesh> pair =
      SMM::make_pose_pair(mesh, bends, options, [&](const char* s, double) { stages.push_back(s); });
  EXPECT_EQ(stages, (std::vector<std::string>{"bend 1", "reorder", "done"}));
  EXPECT_EQ(pair.labels, SMM::part_labels(mesh, bends, options));
  ASSERT_EQ(pair.bends.size(), 1u);
  EXPECT_EQ(*pair.bends[0].axis, *SMM::resolve_bends(mesh, bends, options)[0].axis);
  const std::vector<Vector3d> truth = positions(pair.ground_truth), target = positions(pair.target);
  EXPECT_EQ(truth, positions(SMM::bend_mesh(mesh, bends, options)));
  ASSERT_EQ(truth.size(), target.size());
  EXPECT_NE(truth, target);  // reordered ...
  auto sorted = [](std::vector<Vector3d> x) {
    std::sort(x.begin(), x.end(), [](const Vector3d& a, const Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    return x;
  };
  EXPECT_EQ(sorted(truth), sorted(target));  // ... the same points
  EXPECT_TRUE(CGAL::is_closed(pair.target));

  options.remesh_edge_length = 0.04;
  const SMM::Pose_pair<Mesh> resampled = SMM::make_pose_pair(mesh, bends, options);
  EXPECT_TRUE(CGAL::is_closed(resampled.target));
  EXPECT_NE(resampled.target.number_of_vertices(), mesh.number_of_vertices());
  const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(pair.ground_truth);
  for (const Vector3d& p : positions(resampled.target))
    EXPECT_TRUE(p.x() >= box.xmin() - 1e-3 && p.x() <= box.xmax() + 1e-3 && p.y() >= box.ymin() - 1e-3 &&
                p.y() <= box.ymax() + 1e-3 && p.z() >= box.zmin() - 1e-3 && p.z() <= box.zmax() + 1e-3)
        << p.transpose();

  options.seed = 0;
  options.crop = SMM::Crop_region::ball({-4, 0, 0}, 1);
  const SMM::Pose_pair<Mesh> scan = SMM::make_pose_pair(mesh, bends, options);
  EXPECT_NE(scan.target.number_of_vertices(), mesh.number_of_vertices());
  EXPECT_FALSE(CGAL::is_closed(scan.target));
  EXPECT_EQ(positions(scan.ground_truth), truth);
}

TEST(PosePair, PolyhedronGivesTheSameGroundTruth) {
  const Mesh mesh = capsule();
  fixtures::Polyhedron polyhedron;
  CGAL::copy_face_graph(mesh, polyhedron);
  const std::vector<SMM::Joint_bend> bends = {SMM::Joint_bend{{1, 0, 0}, {1, 0, 0}, 30}};
  const Mesh expected = SMM::bend_mesh(mesh, bends);
  const fixtures::Polyhedron posed = SMM::bend_mesh(polyhedron, bends);
  std::map<std::array<double, 3>, Point> expected_of;  // rest position -> expected position
  for (auto v : mesh.vertices())
    expected_of[{mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z()}] = expected.point(v);
  auto rest = polyhedron.vertices_begin();
  for (auto v = posed.vertices_begin(); v != posed.vertices_end(); ++v, ++rest) {
    const Point& p = rest->point();
    EXPECT_LT(std::sqrt(CGAL::squared_distance(v->point(), expected_of.at({p.x(), p.y(), p.z()}))),
              1e-5 * diagonal(mesh));  // ARAP's convergence tolerance
  }
  EXPECT_EQ(posed.size_of_vertices(), mesh.number_of_vertices());
}

TEST(PosePair, HandThumbBendWhenCgalDataIsPresent) {
  const std::string path = fixtures::cgal_sample_mesh("hand.off");
  if (path.empty()) GTEST_SKIP() << "CGAL's hand.off not installed (libcgal-demo)";
  Mesh hand;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, hand));
  SMM::Pose_pair_options options;
  options.band_width = 0.08;
  const std::vector<SMM::Joint_bend> bends = {SMM::Joint_bend{{0.2, -0.25, 0.25}, {0, -1, 0}, 40}};
  const std::vector<int> labels = SMM::part_labels(hand, bends, options);
  const long thumb = std::count(labels.begin(), labels.end(), 1);
  EXPECT_GT(thumb, 50);
  EXPECT_LT(thumb, long(labels.size()) / 5);
  const std::vector<Vector3d> x = positions(hand), y = positions(SMM::bend_mesh(hand, bends, options));
  const std::vector<SMM::Joint_bend> resolved = SMM::resolve_bends(hand, bends, options);
  const double diag = diagonal(hand), half = options.band_width * diag / 2;
  const Eigen::Isometry3d rigid = rotation_about(bends[0].point, *resolved[0].axis, bends[0].degrees);
  for (std::size_t v = 0; v < x.size(); ++v) {
    const double s = (x[v] - bends[0].point).dot(resolved[0].normal);
    if (s <= -half) EXPECT_EQ(y[v], x[v]) << v;
    if (s >= half && labels[v] == 1)
      EXPECT_LT((y[v] - rigid * x[v]).norm(), 1e-6 * diag) << v;
  }
}

// The pose pairs of the user manual (doc/Surface_mesh_matching/make_pose_pair.md).
TEST(PosePair, ManualExamplesGiveCleanPosesWhenCgalDataIsPresent) {
  struct Example {
    std::string mesh;
    std::vector<SMM::Joint_bend> bends;
    double remesh;
    std::vector<long> labelled;  // vertices per label 1, 2, ...
  };
  const std::vector<Example> examples = {
      {"hand.off",
       {SMM::Joint_bend{{0.2, -0.21, 0.25}, {0, -1, 0}, 30}, SMM::Joint_bend{{0.2, -0.32, 0.2}, {0, -1, 0}, 45},
        SMM::Joint_bend{{0, 0, -0.35}, {0, 0, 1}, 30}},
       0.015,
       {83, 58, 947}},
      {"armadillo.off",
       {SMM::Joint_bend{{-52, 65, -20}, {0, 0, -1}, 45}, SMM::Joint_bend{{52, 65, -15}, {0, 0, -1}, -45},
        SMM::Joint_bend{{-32, -25, 11}, {0, -1, 0}, 40, Vector3d::UnitX()}},
       0.008,
       {1846, 1586, 1935}}};
  for (const Example& example : examples) {
    const std::string path = fixtures::cgal_sample_mesh(example.mesh);
    if (path.empty()) GTEST_SKIP() << "CGAL's " << example.mesh << " not installed (libcgal-demo)";
    Mesh mesh;
    ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, mesh));
    SMM::Pose_pair_options options;
    options.remesh_edge_length = example.remesh;
    const SMM::Pose_pair<Mesh> pair = SMM::make_pose_pair(mesh, example.bends, options);
    for (std::size_t k = 0; k < example.labelled.size(); ++k)
      EXPECT_EQ(std::count(pair.labels.begin(), pair.labels.end(), int(k) + 1), example.labelled[k])
          << example.mesh << " label " << k + 1;
    EXPECT_FALSE(CGAL::Polygon_mesh_processing::does_self_intersect(pair.ground_truth)) << example.mesh;
    EXPECT_TRUE(CGAL::is_closed(pair.target)) << example.mesh;
    EXPECT_NE(pair.target.number_of_vertices(), mesh.number_of_vertices()) << example.mesh;
  }
}

TEST(PosePair, InvalidInputIsRejectedWithAMessage) {
  const Mesh mesh = capsule();
  const double nan = std::nan("");
  auto bend = [&](const SMM::Joint_bend& b) { return [&mesh, b] { SMM::bend_mesh(mesh, {b}); }; };
  expect_invalid([&] { SMM::bend_mesh(mesh, {}); }, "no bend");
  expect_invalid(bend(SMM::Joint_bend{{3.9, 0, 0}, {1, 0, 0}, 30}), "empty handle");
  expect_invalid(bend(SMM::Joint_bend{{9, 0, 0}, {1, 0, 0}, 30}), "outside the mesh's bounding box");
  expect_invalid(bend(SMM::Joint_bend{{1, 0, 0}, {1, 0, 0}, nan}), "non-finite");
  expect_invalid(bend(SMM::Joint_bend{{1, nan, 0}, {1, 0, 0}, 30}), "non-finite");
  expect_invalid(bend(SMM::Joint_bend{{1, 0, 0}, {0, 0, 0}, 30}), "normal is zero");
  expect_invalid(bend(SMM::Joint_bend{{1, 0, 0}, {1, 0, 0}, 30, Vector3d(2, 0, 0)}), "parallel");
  expect_invalid([&] {
    SMM::Pose_pair_options narrow;
    narrow.band_width = 0.005;
    SMM::bend_mesh(mesh, {SMM::Joint_bend{{1.1, 0, 0}, {1, 0, 0}, 30}}, narrow);
  }, "band");
  expect_invalid([&] {
    SMM::bend_mesh(mesh, {SMM::Joint_bend{{0, 0, 0}, {1, 0, 0}, 30}, SMM::Joint_bend{{0.3, 0, 0}, {1, 0, 0}, 30}});
  }, "overlap without nesting");

  Mesh quad;
  auto a = quad.add_vertex(Point(0, 0, 0)), b = quad.add_vertex(Point(1, 0, 0)),
       c = quad.add_vertex(Point(1, 1, 0)), d = quad.add_vertex(Point(0, 1, 0));
  quad.add_face(a, b, c, d);
  expect_invalid([&] { SMM::bend_mesh(quad, {SMM::Joint_bend{{0.5, 0.5, 0}, {1, 0, 0}, 30}}); }, "triangle");
  expect_invalid([&] { SMM::bend_mesh(Mesh(), {SMM::Joint_bend{{0, 0, 0}, {1, 0, 0}, 30}}); }, "empty");

  Mesh copy = mesh;
  expect_invalid([&] { SMM::resample(copy, 0); }, "edge length");
  expect_invalid([&] { SMM::resample(copy, 1e-5); }, "too small");
  expect_invalid([&] { SMM::crop(copy, SMM::Crop_region::ball({0, 0, 0}, 100)); }, "whole mesh");
  expect_invalid([&] { SMM::crop(copy, SMM::Crop_region::ball({0, 0, 50}, 1)); }, "no vertex");
  expect_invalid([&] { SMM::crop(copy, SMM::Crop_region::ball({0, 0, 0}, -1)); }, "radius");
  expect_invalid([&] { SMM::crop(copy, SMM::Crop_region::half_space({0, 0, 0}, {0, 0, 0})); }, "normal");
  EXPECT_EQ(positions(copy), positions(mesh));  // failed calls leave the mesh untouched
}
