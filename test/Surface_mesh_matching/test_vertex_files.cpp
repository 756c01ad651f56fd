// Readers of the label, landmark, part-tree and curve files: what they return on good files
// (known answers, line numbers counted with comments and blank lines) and the message of each
// refusal (file, line, problem). The tools' mesh reading: the artefacts it repairs keeping the
// vertex indexing, and what it refuses.
#include <CGAL/Surface_mesh_matching/IO/vertex_files.h>

#include "Mesh_io.h"
#include "expect_invalid.h"
#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

namespace {

namespace io = CGAL::Surface_mesh_matching::IO;
using fixtures::expect_invalid;

TEST(VertexFiles, LabelsAreReadInVertexOrderWithCommentsAndBlankLinesSkipped) {
  EXPECT_EQ(io::parse_vertex_labels("# parts\n0\n\n+2\r\n-1\n  7  \n", "l.txt", 4), (std::vector<int>{0, 2, -1, 7}));
  EXPECT_EQ(io::parse_vertex_labels("2147483647\n-2147483648\n", "l.txt").size(), 2u);
}

TEST(VertexFiles, BadLabelFilesAreRefusedNamingFileLineAndProblem) {
  expect_invalid([] { io::parse_vertex_labels("0\n1\n", "l.txt", 3); }, "l.txt: 2 labels for a template of 3 vertices");
  expect_invalid([] { io::parse_vertex_labels("0\n# c\none\n", "l.txt"); }, "l.txt: line 3: 'one' is not an integer");
  expect_invalid([] { io::parse_vertex_labels("1.5\n", "l.txt"); }, "line 1: '1.5' is not an integer");
  expect_invalid([] { io::parse_vertex_labels("2147483648\n", "l.txt"); }, "line 1: '2147483648' is out of the range");
  expect_invalid([] { io::parse_vertex_labels("1 2\n", "l.txt"); }, "line 1: expected one integer label, got 2 words");
  expect_invalid([] { io::parse_vertex_labels("", "l.txt"); }, "l.txt: holds no labels");
  expect_invalid([] { io::parse_vertex_labels(std::string("0\n\x01\xff\n", 5), "l.txt"); }, "line 2: '?" "?' is not an integer");
  expect_invalid([] { io::read_vertex_labels("/nonexistent/l.txt"); }, "/nonexistent/l.txt: cannot open");
}

TEST(VertexFiles, LandmarksAreCheckedForRangeAndDuplicates) {
  const std::vector<io::Vertex_pair> pairs = io::parse_vertex_pairs("0 5\n# x\n3 2\n", "m.txt", 4, 6);
  EXPECT_EQ(pairs, (std::vector<io::Vertex_pair>{{0, 5}, {3, 2}}));
  expect_invalid([] { io::parse_vertex_pairs("0 6\n", "m.txt", 4, 6); }, "m.txt: line 1: vertex 6 does not exist (the target has 6 vertices)");
  expect_invalid([] { io::parse_vertex_pairs("-1 0\n", "m.txt", 4, 6); }, "line 1: vertex -1 does not exist (the template has 4");
  expect_invalid([] { io::parse_vertex_pairs("1 2\n\n1 3\n", "m.txt"); }, "line 3: template vertex 1 already has a landmark (line 1)");
  expect_invalid([] { io::parse_vertex_pairs("1\n", "m.txt"); }, "line 1: expected 'template_vertex target_vertex', got 1 words");
  expect_invalid([] { io::parse_vertex_pairs("1 2 3\n", "m.txt", 0, 0, "subject"); }, "expected 'template_vertex subject_vertex'");
  expect_invalid([] { io::parse_vertex_pairs("1 x\n", "m.txt"); }, "line 1: 'x' is not an integer");
  expect_invalid([] { io::parse_vertex_pairs("# none\n", "m.txt"); }, "m.txt: holds no landmarks");
}

TEST(VertexFiles, PartTreesRefuseSelfParentsAndSecondParents) {
  EXPECT_EQ(io::parse_part_tree("1 0\n2 1\n", "t.txt"), (io::Part_tree{{1, 0}, {2, 1}}));
  expect_invalid([] { io::parse_part_tree("1 1\n", "t.txt"); }, "t.txt: line 1: part 1 is its own parent");
  expect_invalid([] { io::parse_part_tree("1 0\n2 0\n1 2\n", "t.txt"); }, "line 3: part 1 already has a parent (line 1)");
  expect_invalid([] { io::parse_part_tree("1 zero\n", "t.txt"); }, "line 1: 'zero' is not an integer");
  expect_invalid([] { io::parse_part_tree("", "t.txt"); }, "t.txt: holds no 'child parent' line");
}

TEST(VertexFiles, CurvesAreVertexListsOrPointsInThrees) {
  const std::vector<io::Curve_line> c = io::parse_curves("0 1 2\nxyz 1 2 3 4 5 6.5\n", "c.txt", 3, true);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].vertices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(c[0].points.rows(), 0);
  ASSERT_EQ(c[1].points.rows(), 2);
  EXPECT_EQ(c[1].points(1, 2), 6.5);
  expect_invalid([] { io::parse_curves("0 3\n", "c.txt", 3); }, "line 1: vertex 3 does not exist (the surface has 3 vertices)");
  expect_invalid([] { io::parse_curves("xyz 1 2 3\n", "c.txt", 3); }, "line 1: 'xyz' points are not allowed here");
  expect_invalid([] { io::parse_curves("xyz 1 2\n", "c.txt", 3, true); }, "line 1: 'xyz' needs a positive multiple of 3 numbers, got 2");
  expect_invalid([] { io::parse_curves("xyz 1 2 inf\n", "c.txt", 3, true); }, "line 1: 'inf' is not a finite number");
  expect_invalid([] { io::parse_curves("\n\n", "c.txt", 3); }, "c.txt: holds no curve");
}

// ---------------------------------------------------------------------------- mesh reading

/// Writes (V, F) as an OFF file in the temporary directory and returns its path.
std::string write_off(const std::string& name, const fixtures::Matrices& m) {
  const std::string path = (std::filesystem::temp_directory_path() / ("mesh_io_" + name)).string();
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << m.V.rows() << " " << m.F.rows() << " 0\n";
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) out << "3 " << m.F(f, 0) << " " << m.F(f, 1) << " " << m.F(f, 2) << "\n";
  return path;
}

/// read_mesh's result as matrices (row i = vertex i), and what it printed on stderr.
fixtures::Matrices read_back(const std::string& path, std::string* warnings = nullptr) {
  testing::internal::CaptureStderr();
  command_line::Surface_mesh mesh;
  try {
    mesh = command_line::read_mesh(path);
  } catch (...) {
    testing::internal::GetCapturedStderr();
    throw;
  }
  const std::string printed = testing::internal::GetCapturedStderr();
  if (warnings) *warnings = printed;
  fixtures::Matrices m;
  m.V.resize(Eigen::Index(num_vertices(mesh)), 3);
  for (auto v : mesh.vertices())
    for (int c = 0; c < 3; ++c) m.V(Eigen::Index(v), c) = mesh.point(v)[c];
  m.F.resize(Eigen::Index(num_faces(mesh)), 3);
  for (auto f : mesh.faces()) {
    int c = 0;
    for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) m.F(Eigen::Index(f), c++) = int(v);
  }
  return m;
}

/// Whether faces a and b list the same vertices in the same cyclic order.
bool same_oriented_face(const Eigen::RowVector3i& a, const Eigen::RowVector3i& b) {
  for (int k = 0; k < 3; ++k)
    if (a(0) == b(k) && a(1) == b((k + 1) % 3) && a(2) == b((k + 2) % 3)) return true;
  return false;
}

void expect_refused(const std::string& path, const std::string& text) {
  try {
    read_back(path);
    ADD_FAILURE() << path << " was read; expected a refusal mentioning \"" << text << "\"";
  } catch (const command_line::Bad_input& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(MeshReading, OneReversedFaceIsReorientedWithTheVertexIndexingKept) {
  const fixtures::Matrices sphere = fixtures::icosphere(2);
  // Whichever face is reversed, that one face is turned back (each component keeps the
  // orientation most of its faces have), and no vertex moves or is renumbered.
  for (Eigen::Index reversed : {Eigen::Index(0), Eigen::Index(57)}) {
    fixtures::Matrices m = sphere;
    std::swap(m.F(reversed, 1), m.F(reversed, 2));
    const std::string path = write_off("reversed_" + std::to_string(reversed) + ".off", m);
    std::string warnings;
    const fixtures::Matrices read = read_back(path, &warnings);
    EXPECT_EQ(read.V, sphere.V);
    ASSERT_EQ(read.F.rows(), sphere.F.rows());
    for (Eigen::Index f = 0; f < read.F.rows(); ++f)
      EXPECT_TRUE(same_oriented_face(read.F.row(f), sphere.F.row(f))) << "face " << f << " of " << path;
    EXPECT_EQ(warnings, "warning: " + path + ": reversed 1 faces oriented against their neighbours\n");
  }
  // A consistently oriented file is read as it is, silently, even inward.
  fixtures::Matrices inward = sphere;
  inward.F.col(1).swap(inward.F.col(2));
  std::string warnings;
  const fixtures::Matrices read = read_back(write_off("inward.off", inward), &warnings);
  EXPECT_EQ(read.V, inward.V);
  for (Eigen::Index f = 0; f < read.F.rows(); ++f) EXPECT_TRUE(same_oriented_face(read.F.row(f), inward.F.row(f)));
  EXPECT_EQ(warnings, "");
}

TEST(MeshReading, CoincidentVerticesAreSeparatedForTheDiscreteOperators) {
  // Edge (a, b) split by a new vertex placed exactly on a: two zero-area faces.
  const fixtures::Matrices sphere = fixtures::icosphere(2);
  const int a = sphere.F(0, 0), b = sphere.F(0, 1), added = int(sphere.V.rows());
  fixtures::Matrices m;
  m.V.resize(sphere.V.rows() + 1, 3);
  m.V.topRows(sphere.V.rows()) = sphere.V;
  m.V.row(added) = sphere.V.row(a);
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f) {
    Eigen::RowVector3i t = sphere.F.row(f);
    int ia = -1;
    for (int c = 0; c < 3; ++c)
      if (t(c) == a && (t((c + 1) % 3) == b || t((c + 2) % 3) == b)) ia = c;
    if (ia < 0) {
      faces.push_back(t);
      continue;
    }
    const int c = t((ia + 1) % 3) == b ? ia : (ia + 2) % 3;  // the edge runs t(c) -> t(c + 1)
    Eigen::RowVector3i t1 = t, t2 = t;
    t1((c + 1) % 3) = added;
    t2(c) = added;
    faces.push_back(t1);
    faces.push_back(t2);
  }
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) = faces[f];
  const std::string path = write_off("coincident.off", m);
  using CGAL::Surface_mesh_flows::Discrete_geometry;
  EXPECT_THROW(Discrete_geometry::from_mesh(fixtures::to_mesh(m)), CGAL::Deformable_shape_analysis::Invalid_input);

  std::string warnings;
  const fixtures::Matrices read = read_back(path, &warnings);
  EXPECT_EQ(read.F, m.F);
  ASSERT_EQ(read.V.rows(), m.V.rows());
  EXPECT_EQ(read.V.topRows(added), m.V.topRows(added));  // only the higher index of the pair moves
  const double edge = (sphere.V.row(a) - sphere.V.row(b)).norm();
  EXPECT_GT((read.V.row(added) - m.V.row(added)).norm(), 0);
  EXPECT_LT((read.V.row(added) - m.V.row(added)).norm(), 1e-2 * edge);
  EXPECT_NE(warnings.find("warning: " + path + ": found 2 zero-area faces; moved 1 vertices"), std::string::npos)
      << warnings;
  const Discrete_geometry g = Discrete_geometry::from_mesh(fixtures::to_mesh(read));
  EXPECT_GT(g.mass().minCoeff(), 0);
  EXPECT_TRUE(g.cotangent_laplacian().coeffs().allFinite());
}

TEST(MeshReading, WhatCannotBeRepairedWithoutRenumberingIsRefusedNamingIt) {
  const fixtures::Matrices sphere = fixtures::icosphere(1);
  // A fin: a third face on the edge of face 0.
  fixtures::Matrices fin = sphere;
  fin.V.conservativeResize(sphere.V.rows() + 1, 3);
  fin.V.row(sphere.V.rows()) << 0, 0, 3;
  fin.F.conservativeResize(sphere.F.rows() + 1, 3);
  fin.F.row(sphere.F.rows()) << sphere.F(0, 0), sphere.F(0, 1), int(sphere.V.rows());
  expect_refused(write_off("fin.off", fin),
                 "an edge has more than two faces (the first joins vertices " +
                     std::to_string(std::min(sphere.F(0, 0), sphere.F(0, 1))) + " and " +
                     std::to_string(std::max(sphere.F(0, 0), sphere.F(0, 1))) + ")");
  // Two tetrahedra sharing vertex 0 only: a pinched vertex.
  fixtures::Matrices pinched;
  pinched.V.resize(7, 3);
  pinched.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  pinched.F.resize(8, 3);
  pinched.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;
  expect_refused(write_off("pinched.off", pinched), "vertex 0 is pinched");
  // Every face with a repeated vertex, a NaN in a binary PLY (text OFF readers refuse "nan").
  fixtures::Matrices repeated = sphere;
  repeated.F.col(1) = repeated.F.col(0);
  expect_refused(write_off("repeated.off", repeated), "every face has a repeated vertex");
  const std::string ply = (std::filesystem::temp_directory_path() / "mesh_io_nan.ply").string();
  {
    std::ofstream out(ply, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0, 0, 1, 0};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const unsigned char three = 3;
    const int face[3] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(face), sizeof face);
  }
  expect_refused(ply, "vertex 1 has a non-finite coordinate");
}

}  // namespace
