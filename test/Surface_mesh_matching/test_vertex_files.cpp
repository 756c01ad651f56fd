// Readers of the label, landmark, part-tree and curve files: what they return on good files
// (known answers, line numbers counted with comments and blank lines) and the message of each
// refusal (file, line, problem).
#include <CGAL/Surface_mesh_matching/IO/vertex_files.h>

#include "expect_invalid.h"

#include <gtest/gtest.h>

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

}  // namespace
