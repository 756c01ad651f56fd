// SPDX-License-Identifier: LGPL-3.0-or-later
// Readers and writers of the cortical surface formats: round trips on synthetic data, the real
// template surfaces of ../shared/data/cortex (skipped when absent), the repairs, bad input.
#include <CGAL/Cortical_surface_matching/IO/freesurfer_io.h>
#include <CGAL/Cortical_surface_matching/IO/gifti_io.h>
#include <CGAL/Cortical_surface_matching/IO/mni_obj_io.h>
#include <CGAL/Cortical_surface_matching/IO/mz3_io.h>
#include <CGAL/Cortical_surface_matching/IO/polygon_soup_io.h>
#include <CGAL/Cortical_surface_matching/IO/read_cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/repair_surface.h>
#include <CGAL/Cortical_surface_matching/IO/text_io.h>

#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include "test_fixtures.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

namespace cio = CGAL::Cortical_surface_matching::IO;
namespace fs = std::filesystem;
using CGAL::Surface_mesh_flows::Invalid_input;

/// A fresh directory under the system's temporary directory, removed at the end of the test.
class Temp_dir {
public:
  Temp_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("cortical_io_test_" + std::string(info->name()) + "_" +
                                        std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ~Temp_dir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string operator()(const std::string& name) const { return (dir_ / name).string(); }

private:
  fs::path dir_;
};

cio::Surface sphere_surface(int levels = 2) {
  const fixtures::Matrices m = fixtures::icosphere(levels, 70.0, Eigen::RowVector3d(-30, 5, 12));
  cio::Surface s;
  s.vertices = m.V;
  s.faces = m.F;
  return s;
}

/// The vertices rounded to float, as the float32 formats store them.
cio::Vertex_matrix as_float(const cio::Vertex_matrix& V) { return V.cast<float>().cast<double>(); }

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void put_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

cio::Labels synthetic_labels(std::size_t n) {
  cio::Labels l;
  for (std::size_t i = 0; i < n; ++i) l.values.push_back(i % 7 == 3 ? -1 : int((i * 5) % 6) * 2);
  l.table = cio::make_label_table(l.values);
  l.table.entries[1].name = "superior frontal";
  l.table.entries[2].rgba = {{220, 20, 10, 255}};
  return l;
}

/// Every directed edge occurs at most once (consistent orientation of a manifold surface).
bool consistently_oriented(const cio::Face_matrix& F) {
  std::set<std::pair<int, int>> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (!directed.emplace(F(f, c), F(f, (c + 1) % 3)).second) return false;
  return true;
}

double signed_volume(const cio::Surface& s) {
  double v = 0;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.faces(f, 0)), b = s.vertices.row(s.faces(f, 1)),
                          c = s.vertices.row(s.faces(f, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

fixtures::Mesh to_surface_mesh(const cio::Surface& s) {
  fixtures::Matrices m{s.vertices, s.faces};
  return fixtures::to_mesh(m);
}

#define EXPECT_IO_ERROR(statement, file_fragment, message_fragment)                          \
  do {                                                                                      \
    try {                                                                                   \
      statement;                                                                            \
      ADD_FAILURE() << "no exception from " #statement;                                     \
    } catch (const cio::Io_error& e) {                                                      \
      EXPECT_NE(std::string(e.what()).find(file_fragment), std::string::npos) << e.what();  \
      EXPECT_NE(std::string(e.what()).find(message_fragment), std::string::npos) << e.what(); \
    }                                                                                       \
  } while (0)

// ---------------------------------------------------------------------------- round trips

TEST(CorticalIo, FreesurferSurfaceRoundTripPlainAndGzip) {
  Temp_dir tmp;
  const cio::Surface s = sphere_surface();
  for (const std::string name : {"lh.white", "lh.white.gz"}) {
    cio::write_freesurfer_surface(tmp(name), s);
    cio::Surface_format format;
    const cio::Surface r = cio::read_surface(tmp(name), &format);
    EXPECT_EQ(format, cio::Surface_format::freesurfer);
    EXPECT_EQ(r.faces, s.faces);
    EXPECT_EQ(r.vertices, as_float(s.vertices));  // exact at float precision
  }
  const std::string bytes = file_bytes(tmp("lh.white"));
  EXPECT_EQ(static_cast<unsigned char>(bytes[2]), 0xFE);
  EXPECT_EQ(bytes.size(), 3 + std::string("created by CGAL Cortical_surface_matching\n\n").size() + 8 +
                              12 * s.number_of_vertices() + 12 * s.number_of_faces());
  const std::string gz = file_bytes(tmp("lh.white.gz"));
  EXPECT_EQ(static_cast<unsigned char>(gz[0]), 0x1f);  // really compressed
}

TEST(CorticalIo, CurvAnnotAndLabelRoundTrips) {
  Temp_dir tmp;
  std::vector<double> curv;
  for (int i = 0; i < 500; ++i) curv.push_back(std::sin(i * 0.37) * 3.25);
  cio::write_freesurfer_curv(tmp("lh.sulc"), curv, 996);
  const std::vector<double> c = cio::read_scalars(tmp("lh.sulc"));
  ASSERT_EQ(c.size(), curv.size());
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i], double(float(curv[i])));

  const cio::Labels l = synthetic_labels(500);
  cio::write_freesurfer_annot(tmp("lh.test.annot"), l);
  const cio::Labels r = cio::read_labels(tmp("lh.test.annot"));
  EXPECT_EQ(r.values, l.values);
  ASSERT_EQ(r.table.entries.size(), l.table.entries.size());
  for (std::size_t k = 0; k < l.table.entries.size(); ++k) {
    EXPECT_EQ(r.table.entries[k].index, l.table.entries[k].index);
    EXPECT_EQ(r.table.entries[k].name, l.table.entries[k].name);
    EXPECT_EQ(r.table.entries[k].rgba, l.table.entries[k].rgba);
  }

  cio::Label_subset subset;
  subset.vertices = {3, 17, 250, 499};
  subset.positions.resize(4, 3);
  subset.positions << 1.5, -2.25, 3, 0.1, 0.2, 0.3, -70.125, 12, 8, 1e-3, 2, 3;
  subset.values = {0.7, 0, -1, 2.5};
  cio::write_freesurfer_label(tmp("lh.V1.label"), subset);
  const cio::Label_subset back = cio::read_freesurfer_label(tmp("lh.V1.label"));
  EXPECT_EQ(back.vertices, subset.vertices);
  EXPECT_EQ(back.positions, subset.positions);
  EXPECT_EQ(back.values, subset.values);
  cio::Per_vertex_options o;
  o.expected_vertices = 500;
  const cio::Labels mask = cio::read_labels(tmp("lh.V1.label"), o);
  EXPECT_EQ(std::count(mask.values.begin(), mask.values.end(), 1), 4);
  EXPECT_EQ(mask.values[250], 1);
  EXPECT_EQ(mask.values[251], 0);
}

TEST(CorticalIo, AnnotOriginalColourTableFormat) {
  // Hand-built file in the pre-version-2 layout: entries numbered by position.
  cio::internal::Byte_writer w;
  w.i32(3);
  const int values[3] = {10 + 20 * 256 + 30 * 65536, 0, 40 + 50 * 256 + 60 * 65536};
  for (int v = 0; v < 3; ++v) { w.i32(v); w.i32(values[v]); }
  w.i32(1);
  w.i32(2);  // two entries
  w.i32(4); w.str(std::string("ctb") + '\0');
  const char* names[2] = {"first", "second"};
  const int rgb[2][3] = {{10, 20, 30}, {40, 50, 60}};
  for (int e = 0; e < 2; ++e) {
    w.i32(int(std::strlen(names[e]) + 1));
    w.str(std::string(names[e]) + '\0');
    for (int c = 0; c < 3; ++c) w.i32(rgb[e][c]);
    w.i32(0);
  }
  const cio::Labels l = cio::parse_freesurfer_annot(w.bytes, "old.annot");
  EXPECT_EQ(l.values, (std::vector<int>{0, -1, 1}));
  ASSERT_EQ(l.table.entries.size(), 2u);
  EXPECT_EQ(l.table.entries[1].name, "second");
  EXPECT_EQ(l.table.entries[1].rgba[3], 255);
}

TEST(CorticalIo, GiftiRoundTrips) {
  Temp_dir tmp;
  const cio::Surface s = sphere_surface();
  cio::Gifti_write_options options;
  options.anatomical_structure = "CortexLeft";
  for (const std::string name : {"lh.surf.gii", "lh.surf.gii.gz"}) {
    cio::write_gifti_surface(tmp(name), s, options);
    cio::Surface_format format;
    const cio::Surface r = cio::read_surface(tmp(name), &format);
    EXPECT_EQ(format, cio::Surface_format::gifti);
    EXPECT_EQ(r.faces, s.faces);
    EXPECT_EQ(r.vertices, as_float(s.vertices));
  }
  EXPECT_NE(file_bytes(tmp("lh.surf.gii")).find("CortexLeft"), std::string::npos);

  std::vector<double> thickness;
  for (std::size_t i = 0; i < s.number_of_vertices(); ++i) thickness.push_back(1.5 + std::cos(double(i)));
  cio::write_gifti_scalars(tmp("lh.thickness.shape.gii"), thickness);
  const std::vector<double> t = cio::read_scalars(tmp("lh.thickness.shape.gii"));
  ASSERT_EQ(t.size(), thickness.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t[i], double(float(thickness[i])));

  const cio::Labels l = synthetic_labels(s.number_of_vertices());
  cio::write_gifti_labels(tmp("lh.aparc.label.gii"), l);
  const cio::Labels r = cio::read_labels(tmp("lh.aparc.label.gii"));
  EXPECT_EQ(r.values, l.values);
  ASSERT_EQ(r.table.entries.size(), l.table.entries.size());
  for (std::size_t k = 0; k < l.table.entries.size(); ++k) {
    EXPECT_EQ(r.table.entries[k].index, l.table.entries[k].index);
    EXPECT_EQ(r.table.entries[k].name, l.table.entries[k].name);
    EXPECT_EQ(r.table.entries[k].rgba, l.table.entries[k].rgba);  // 0-255 survives /255 and back
  }
}

TEST(CorticalIo, Mz3SoupAndTextRoundTrips) {
  Temp_dir tmp;
  cio::Surface s = sphere_surface();
  s.vertices(5, 0) = 1.0 / 3.0;  // not a float: the text formats must keep every digit
  cio::Mz3_data d;
  d.surface = s;
  std::vector<double> layer;
  for (std::size_t i = 0; i < s.number_of_vertices(); ++i) layer.push_back(double(int(i % 35) - 1));
  d.layers.push_back(layer);
  cio::write_mz3(tmp("lh.mz3"), d);
  cio::Surface_format format;
  const cio::Surface m = cio::read_surface(tmp("lh.mz3"), &format);
  EXPECT_EQ(format, cio::Surface_format::mz3);
  EXPECT_EQ(m.faces, s.faces);
  EXPECT_EQ(m.vertices, as_float(s.vertices));
  EXPECT_EQ(cio::read_labels(tmp("lh.mz3")).values, std::vector<int>(layer.begin(), layer.end()));

  for (const std::string name : {"lh.off", "lh.ply", "lh.obj", "lh.off.gz"}) {
    cio::write_polygon_soup_surface(tmp(name), s);
    const cio::Surface r = cio::read_surface(tmp(name));
    EXPECT_EQ(r.faces, s.faces) << name;
    EXPECT_EQ(r.vertices, s.vertices) << name;  // bit-exact
  }

  std::vector<double> values = {0.1, -2.5e-7, 1.0 / 3.0, 12345.678};
  cio::write_text_scalars(tmp("v.txt"), values);
  EXPECT_EQ(cio::read_scalars(tmp("v.txt")), values);
  const std::vector<int> labels = {0, 3, -1, 35, 35};
  cio::write_text_labels(tmp("l.txt"), labels);
  EXPECT_EQ(cio::read_labels(tmp("l.txt")).values, labels);

  // One-column CSV with lh then rh: the first n values are the left hemisphere.
  put_bytes(tmp("lh_rh.csv"), "4\n5\n6\n7\n8\n9\n");
  cio::Per_vertex_options first;
  first.first_values = 4;
  EXPECT_EQ(cio::read_labels(tmp("lh_rh.csv"), first).values, (std::vector<int>{4, 5, 6, 7}));
  put_bytes(tmp("atlas.txt"), "0.000000\n67.000000\n");
  EXPECT_EQ(cio::read_labels(tmp("atlas.txt")).values, (std::vector<int>{0, 67}));
}

TEST(CorticalIo, MniObjAndFirstVertices) {
  Temp_dir tmp;
  // Two triangles of hemisphere 1 (vertices 0-3) and one of hemisphere 2 (vertices 4-6).
  const std::string obj =
      "P 0.3 0.3 0.4 10 1 7\n 0 0 0\n 1 0 0\n 0 1 0\n 1 1 0\n 5 0 0\n 6 0 0\n 5 1 0\n"
      "0 0 1\n0 0 1\n0 0 1\n0 0 1\n0 0 1\n0 0 1\n0 0 1\n"
      "3\n0 1 1 1 1\n\n 3 6 9\n\n 0 1 2 2 1 3 4 5 6\n";
  put_bytes(tmp("brain.obj"), obj);
  cio::Surface_format format;
  const cio::Surface s = cio::read_surface(tmp("brain.obj"), &format);
  EXPECT_EQ(format, cio::Surface_format::mni_obj);
  EXPECT_EQ(s.number_of_vertices(), 7u);
  ASSERT_EQ(s.number_of_faces(), 3u);
  EXPECT_EQ(s.faces(1, 2), 3);
  EXPECT_EQ(s.vertices(6, 0), 5.0);
  const cio::Surface lh = cio::first_vertices(s, 4);
  EXPECT_EQ(lh.number_of_vertices(), 4u);
  EXPECT_EQ(lh.number_of_faces(), 2u);
  EXPECT_THROW(cio::first_vertices(s, 5), Invalid_input);  // face 2 straddles
}

TEST(CorticalIo, DetectionByContentNotExtension) {
  Temp_dir tmp;
  const cio::Surface s = sphere_surface(1);
  cio::write_freesurfer_surface(tmp("surface.dat"), s);
  cio::write_gifti_surface(tmp("surface.xml"), s);
  cio::Mz3_data d;
  d.surface = s;
  cio::write_mz3(tmp("surface.bin"), d);
  cio::Surface_format f;
  cio::read_surface(tmp("surface.dat"), &f);
  EXPECT_EQ(f, cio::Surface_format::freesurfer);
  cio::read_surface(tmp("surface.xml"), &f);
  EXPECT_EQ(f, cio::Surface_format::gifti);
  cio::read_surface(tmp("surface.bin"), &f);
  EXPECT_EQ(f, cio::Surface_format::mz3);
}

// ---------------------------------------------------------------------------- repairs

TEST(CorticalIo, RepairReorientsFlippedFacesKeepingVertices) {
  cio::Surface s = sphere_surface(2);
  const cio::Surface original = s;
  for (int f : {7, 100, 201}) std::swap(s.faces(f, 1), s.faces(f, 2));
  ASSERT_FALSE(consistently_oriented(s.faces));
  {
    // CGAL's mesh reader refuses it, as it refuses the onavg pial.
    fixtures::Mesh mesh;
    std::vector<std::vector<std::size_t>> polygons;
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
      polygons.push_back({std::size_t(s.faces(f, 0)), std::size_t(s.faces(f, 1)), std::size_t(s.faces(f, 2))});
    EXPECT_FALSE(CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons));
  }
  const cio::Repair_report r = cio::repair_surface(s);
  // The three reversed (the surface keeps the orientation most of its faces have), not the 317 others.
  EXPECT_EQ(r.reversed_faces, (std::vector<int>{7, 100, 201}));
  EXPECT_FALSE(r.reversed_all);
  EXPECT_EQ(r.repair_messages, 1u);
  EXPECT_TRUE(consistently_oriented(s.faces));
  EXPECT_EQ(s.number_of_vertices(), original.number_of_vertices());
  EXPECT_TRUE(r.vertex_indexing_kept());
  EXPECT_EQ(s.vertices, original.vertices);
  EXPECT_TRUE(r.closed);
  EXPECT_GT(signed_volume(s), 0);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_FALSE(r.messages.empty());
  // The same faces as the original, each oriented as in the original (up to a rotation).
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    bool same = false;
    for (int k = 0; k < 3; ++k)
      same = same || (s.faces(f, 0) == original.faces(f, k) && s.faces(f, 1) == original.faces(f, (k + 1) % 3) &&
                      s.faces(f, 2) == original.faces(f, (k + 2) % 3));
    EXPECT_TRUE(same) << "face " << f;
  }

  // An inward surface is turned outward.
  cio::Surface inward = original;
  inward.faces.col(1).swap(inward.faces.col(2));
  const cio::Repair_report ri = cio::repair_surface(inward);
  EXPECT_TRUE(ri.reversed_all);
  EXPECT_GT(signed_volume(inward), 0);

  // Orientation off: the surface stays as it was and is not a polygon mesh.
  cio::Surface untouched = original;
  for (int f : {7, 100, 201}) std::swap(untouched.faces(f, 1), untouched.faces(f, 2));
  cio::Repair_options off;
  off.orient = false;
  const cio::Repair_report ro = cio::repair_surface(untouched, off);
  EXPECT_FALSE(ro.polygon_mesh);
  EXPECT_FALSE(consistently_oriented(untouched.faces));
}

TEST(CorticalIo, RepairReportsTheMappingOfDuplicatedPinchedVertices) {
  // Two outward tetrahedra sharing vertex 0 only: a pinched (non-manifold) vertex.
  cio::Surface s;
  s.vertices.resize(7, 3);
  s.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  s.faces.resize(8, 3);
  s.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;
  ASSERT_GT(signed_volume(s), 0);
  const cio::Surface before = s;
  cio::Repair_options check_only;
  check_only.orient = false;
  cio::Surface untouched = s;
  EXPECT_FALSE(cio::repair_surface(untouched, check_only).polygon_mesh);
  const cio::Repair_report r = cio::repair_surface(s);
  ASSERT_EQ(r.duplicated_vertices.size(), 1u);
  EXPECT_EQ(r.duplicated_vertices[0], std::make_pair(7, 0));
  EXPECT_FALSE(r.vertex_indexing_kept());
  EXPECT_EQ(s.number_of_vertices(), 8u);
  EXPECT_EQ(s.vertices.row(7), before.vertices.row(0));
  EXPECT_EQ(s.vertices.topRows(7), before.vertices);  // the original rows are unchanged
  EXPECT_TRUE(r.polygon_mesh);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.connected_components, 2u);
  EXPECT_EQ(r.euler_characteristic, 4);
  bool said = false;
  for (const std::string& m : r.messages) said = said || m.find("duplicated 1 pinched vertices") != std::string::npos;
  EXPECT_TRUE(said);
}

/// Splits edge (a, b) of a closed surface by a new vertex placed exactly on a: two zero-area
/// faces from a coincident pair, as on the fsaverage white surface.
cio::Surface with_coincident_vertex(const cio::Surface& s, int& added) {
  const int a = s.faces(0, 0), b = s.faces(0, 1);
  const int m = static_cast<int>(s.number_of_vertices());
  added = m;
  cio::Surface out;
  out.vertices.resize(m + 1, 3);
  out.vertices.topRows(m) = s.vertices;
  out.vertices.row(m) = s.vertices.row(a);
  std::vector<std::array<int, 3>> faces;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
    std::array<int, 3> t{{s.faces(f, 0), s.faces(f, 1), s.faces(f, 2)}};
    int ia = -1, ib = -1;
    for (int c = 0; c < 3; ++c) {
      if (t[c] == a) ia = c;
      if (t[c] == b) ib = c;
    }
    if (ia >= 0 && ib >= 0) {  // a face on the edge: (x, y, o) -> (x, m, o), (m, y, o)
      std::array<int, 3> t1 = t, t2 = t;
      int c = (ib == (ia + 1) % 3) ? ia : ib;  // x = t[c], y = t[c + 1]
      t1[(c + 1) % 3] = m;
      t2[c] = m;
      faces.push_back(t1);
      faces.push_back(t2);
    } else {
      faces.push_back(t);
    }
  }
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    out.faces.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

TEST(CorticalIo, RepairSeparatesCoincidentVerticesForDiscreteGeometry) {
  int added = 0;
  cio::Surface s = with_coincident_vertex(sphere_surface(2), added);
  const cio::Surface before = s;
  using CGAL::Surface_mesh_flows::Discrete_geometry;
  // Without the repair the library's operators refuse the surface.
  EXPECT_THROW(Discrete_geometry::from_mesh(to_surface_mesh(before), {true}), Invalid_input);
  cio::Repair_options no_separation;
  no_separation.separate_coincident_vertices = false;
  cio::Surface kept = before;
  EXPECT_EQ(cio::repair_surface(kept, no_separation).zero_area_faces_left, 2u);

  const cio::Repair_report r = cio::repair_surface(s);
  EXPECT_EQ(r.zero_area_faces, 2u);
  EXPECT_EQ(r.zero_area_faces_left, 0u);
  EXPECT_EQ(r.displaced_vertices, std::vector<int>{added});  // the higher index moves
  EXPECT_EQ(s.number_of_vertices(), before.number_of_vertices());
  EXPECT_EQ(s.faces, before.faces);
  const double edge = 70.0 * 0.3;  // order of the icosphere(2) edge length
  EXPECT_GT(r.max_displacement, 0);
  EXPECT_LT(r.max_displacement, 1e-2 * edge);
  EXPECT_LT((s.vertices - before.vertices).norm(), 1e-2 * edge);
  const Discrete_geometry g = Discrete_geometry::from_mesh(to_surface_mesh(s), {true});
  EXPECT_GT(g.mass().minCoeff(), 0);
}

TEST(CorticalIo, RepairReportsOpenAndNonManifoldSurfaces) {
  cio::Surface s = sphere_surface(1);
  cio::Surface open = s;
  open.faces.conservativeResize(s.faces.rows() - 1, 3);
  const cio::Repair_report r = cio::repair_surface(open);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 3u);
  cio::Repair_options closed;
  closed.require_closed = true;
  try {
    cio::Surface again = open;
    cio::repair_surface(again, closed, "lh.flat.patch");
    ADD_FAILURE() << "an open surface was accepted as closed";
  } catch (const Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("lh.flat.patch"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("open (3 boundary edges)"), std::string::npos) << e.what();
  }
  // A fin: a third face on an edge makes it non-manifold.
  cio::Surface fin = s;
  fin.vertices.conservativeResize(s.vertices.rows() + 1, 3);
  fin.vertices.row(s.vertices.rows()) << 0, 0, 200;
  fin.faces.conservativeResize(s.faces.rows() + 1, 3);
  fin.faces.row(s.faces.rows()) << s.faces(0, 0), s.faces(0, 1), int(s.vertices.rows());
  cio::Repair_options no_orient;
  no_orient.orient = false;
  const cio::Repair_report rf = cio::repair_surface(fin, no_orient);
  EXPECT_EQ(rf.non_manifold_edges, 1u);
  EXPECT_FALSE(rf.polygon_mesh);
  EXPECT_THROW(cio::repair_surface(fin, closed), Invalid_input);
  // NaN coordinate.
  cio::Surface nan = s;
  nan.vertices(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cio::repair_surface(nan), Invalid_input);
}

// ---------------------------------------------------------------------------- bad input

TEST(CorticalIo, BadBinaryFiles) {
  Temp_dir tmp;
  const cio::Surface s = sphere_surface(1);
  cio::write_freesurfer_surface(tmp("lh.white"), s);
  const std::string good = file_bytes(tmp("lh.white"));
  put_bytes(tmp("truncated.white"), good.substr(0, good.size() - 7));
  EXPECT_IO_ERROR(cio::read_surface(tmp("truncated.white")), "truncated.white", "truncated file: the face indices");
  std::string wrong = good;
  wrong[2] = char(0xFA);
  put_bytes(tmp("wrong.white"), wrong);
  EXPECT_IO_ERROR(cio::read_freesurfer_surface(tmp("wrong.white")), "wrong.white", "magic 0xFFFFFE expected");
  EXPECT_IO_ERROR(cio::read_surface(tmp("wrong.white")), "wrong.white", "unknown surface format");
  // NaN coordinate and face out of range.
  cio::Surface bad = s;
  bad.vertices(4, 2) = std::numeric_limits<double>::quiet_NaN();
  cio::internal::Byte_writer w;
  {
    std::string b = good;
    const std::size_t header = b.find("\n\n") + 2 + 8;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::uint32_t u;
    std::memcpy(&u, &nan, 4);
    for (int k = 0; k < 4; ++k) b[header + 4 * 14 + k] = char((u >> (24 - 8 * k)) & 0xFF);
    put_bytes(tmp("nan.white"), b);
    EXPECT_IO_ERROR(cio::read_surface(tmp("nan.white")), "nan.white", "vertex 4 has a non-finite coordinate");
    b = good;
    b[b.size() - 1] = char(0x7F);  // last index of the last face
    put_bytes(tmp("range.white"), b);
    EXPECT_IO_ERROR(cio::read_surface(tmp("range.white")), "range.white", "refers to vertex");
  }
  EXPECT_THROW(cio::write_freesurfer_surface(tmp("x.white"), bad), cio::Io_error);
  // Corrupt gzip: a truncated compressed surface.
  cio::write_freesurfer_surface(tmp("lh.white.gz"), sphere_surface(3));
  const std::string gz = file_bytes(tmp("lh.white.gz"));
  put_bytes(tmp("cut.white.gz"), gz.substr(0, gz.size() / 2));
  EXPECT_IO_ERROR(cio::read_surface(tmp("cut.white.gz")), "cut.white.gz", "truncated compressed data");
  put_bytes(tmp("bad.white.gz"), std::string("\x1f\x8b") + "garbage after a gzip magic");
  EXPECT_IO_ERROR(cio::read_surface(tmp("bad.white.gz")), "bad.white.gz", "corrupt compressed data");
  // Missing and empty files.
  EXPECT_IO_ERROR(cio::read_surface(tmp("missing.white")), "missing.white", "no such file");
  put_bytes(tmp("empty.off"), "");
  EXPECT_IO_ERROR(cio::read_surface(tmp("empty.off")), "empty.off", "empty");

  // curv: truncated, wrong count for the surface, wrong magic.
  cio::write_freesurfer_curv(tmp("lh.curv"), std::vector<double>(42, 0.5));
  const std::string curv = file_bytes(tmp("lh.curv"));
  put_bytes(tmp("cut.curv"), curv.substr(0, curv.size() - 1));
  EXPECT_IO_ERROR(cio::read_scalars(tmp("cut.curv")), "cut.curv", "truncated file: the values");
  cio::Per_vertex_options count;
  count.expected_vertices = 43;
  EXPECT_IO_ERROR(cio::read_scalars(tmp("lh.curv"), count), "lh.curv", "holds 42 values but the surface has 43 vertices");
  EXPECT_IO_ERROR(cio::read_freesurfer_curv(tmp("lh.white")), "lh.white", "not a FreeSurfer curv file");
  EXPECT_IO_ERROR(cio::read_surface(tmp("lh.curv")), "lh.curv", "curv file");

  // annot: vertex count mismatch, truncated, vertex index out of range.
  const cio::Labels l = synthetic_labels(42);
  cio::write_freesurfer_annot(tmp("lh.a.annot"), l);
  EXPECT_IO_ERROR(cio::read_labels(tmp("lh.a.annot"), count), "lh.a.annot", "holds 42 labels but the surface has 43");
  const std::string annot = file_bytes(tmp("lh.a.annot"));
  put_bytes(tmp("cut.annot"), annot.substr(0, 200));
  EXPECT_IO_ERROR(cio::read_labels(tmp("cut.annot")), "cut.annot", "truncated");
  put_bytes(tmp("cut2.annot"), annot.substr(0, annot.size() - 3));
  EXPECT_IO_ERROR(cio::read_labels(tmp("cut2.annot")), "cut2.annot", "truncated");
  std::string far = annot;
  far[4 + 8 * 5 + 3] = char(100);  // vertex field of pair 5 -> 100 >= 42
  put_bytes(tmp("far.annot"), far);
  EXPECT_IO_ERROR(cio::read_labels(tmp("far.annot")), "far.annot", "names vertex 100 of 42");
  // Writing: a label the table does not list, two entries of one colour.
  cio::Labels unlisted = l;
  unlisted.values[3] = 99;
  EXPECT_IO_ERROR(cio::write_freesurfer_annot(tmp("u.annot"), unlisted), "u.annot", "label 99");
  cio::Labels same = l;
  same.table.entries[1].rgba = same.table.entries[0].rgba;
  EXPECT_IO_ERROR(cio::write_freesurfer_annot(tmp("s.annot"), same), "s.annot", "same colour");

  // mz3: wrong magic, future attributes, truncated.
  cio::Mz3_data d;
  d.surface = s;
  cio::write_mz3(tmp("a.mz3"), d);
  const std::string mz3 = file_bytes(tmp("a.mz3"));
  put_bytes(tmp("cut.mz3"), mz3.substr(0, mz3.size() - 5));
  EXPECT_IO_ERROR(cio::read_mz3(tmp("cut.mz3")), "cut.mz3", "truncated");
  std::string future = mz3;
  future[2] = char(0xFF);
  put_bytes(tmp("future.mz3"), future);
  EXPECT_IO_ERROR(cio::read_mz3(tmp("future.mz3")), "future.mz3", "unsupported .mz3 attributes");
  EXPECT_IO_ERROR(cio::read_mz3(tmp("lh.white")), "lh.white", "magic \"MZ\" expected");
}

TEST(CorticalIo, BadTextAndXmlFiles) {
  Temp_dir tmp;
  put_bytes(tmp("labels.txt"), "1\n2\nthree\n4\n");
  EXPECT_IO_ERROR(cio::read_labels(tmp("labels.txt")), "labels.txt", "line 3: \"three\" is not a number");
  put_bytes(tmp("float.txt"), "1\n2.5\n");
  EXPECT_IO_ERROR(cio::read_labels(tmp("float.txt")), "float.txt", "line 2: 2.5");
  cio::Per_vertex_options o;
  o.expected_vertices = 3;
  put_bytes(tmp("short.txt"), "1\n2\n");
  EXPECT_IO_ERROR(cio::read_labels(tmp("short.txt"), o), "short.txt", "holds 2 labels but the surface has 3");
  o.first_values = 5;
  EXPECT_IO_ERROR(cio::read_scalars(tmp("short.txt"), o), "short.txt", "first 5");
  put_bytes(tmp("nan.txt"), "1\nnan\n");
  EXPECT_IO_ERROR(cio::read_scalars(tmp("nan.txt")), "nan.txt", "line 2: non-finite");
  put_bytes(tmp("nan.off"), "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THROW(cio::read_surface(tmp("nan.off")), cio::Io_error);
  put_bytes(tmp("quad.off"), "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  EXPECT_IO_ERROR(cio::read_surface(tmp("quad.off")), "quad.off", "only triangle");
  put_bytes(tmp("range.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_THROW(cio::read_surface(tmp("range.off")), cio::Io_error);
  put_bytes(tmp("garbage.off"), "OFF\n3 1 0\nthis is not a mesh\n");
  EXPECT_IO_ERROR(cio::read_surface(tmp("garbage.off")), "garbage.off", "cannot be read");
  put_bytes(tmp("what.xyz"), "hello\n");
  EXPECT_IO_ERROR(cio::read_surface(tmp("what.xyz")), "what.xyz", "unknown surface format");

  put_bytes(tmp("lh.label"), "#!ascii label\n3\n1 0 0 0 0\n2 0 0 0 0\n");
  EXPECT_IO_ERROR(cio::read_freesurfer_label(tmp("lh.label")), "lh.label", "line 5");
  put_bytes(tmp("far.label"), "#!ascii label\n1\n50 0 0 0 0\n");
  cio::Per_vertex_options ten;
  ten.expected_vertices = 10;
  EXPECT_IO_ERROR(cio::read_labels(tmp("far.label"), ten), "far.label", "vertex 50 out of range for a surface of 10");
  EXPECT_IO_ERROR(cio::read_labels(tmp("far.label")), "far.label", "vertex count is needed");

  put_bytes(tmp("quad.obj.mni"), "P 0.3 0.3 0.4 10 1 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                                 "0 0 1\n0 0 1\n0 0 1\n0 0 1\n1\n0 1 1 1 1\n4\n0 1 2 3\n");
  EXPECT_IO_ERROR(cio::read_mni_obj(tmp("quad.obj.mni")), "quad.obj.mni", "not a triangle");
  put_bytes(tmp("short.obj"), "P 0.3 0.3 0.4 10 1 4\n0 0 0\n1 0 0\n");
  EXPECT_IO_ERROR(cio::read_surface(tmp("short.obj")), "short.obj", "unexpected end of file");

  // GIfTI: malformed XML, a shape file read as a surface, a surface without triangles.
  cio::write_gifti_surface(tmp("good.surf.gii"), sphere_surface(1));
  std::string xml = file_bytes(tmp("good.surf.gii"));
  put_bytes(tmp("broken.surf.gii"), xml.substr(0, xml.size() / 2));
  EXPECT_IO_ERROR(cio::read_surface(tmp("broken.surf.gii")), "broken.surf.gii", "malformed XML");
  cio::write_gifti_scalars(tmp("s.shape.gii"), std::vector<double>(12, 1.0));
  EXPECT_IO_ERROR(cio::read_surface(tmp("s.shape.gii")), "s.shape.gii", "no POINTSET array");
  o = {};
  o.expected_vertices = 13;
  EXPECT_IO_ERROR(cio::read_scalars(tmp("s.shape.gii"), o), "s.shape.gii", "holds 12 values but the surface has 13");
  EXPECT_IO_ERROR(cio::read_labels(tmp("s.shape.gii"), o), "s.shape.gii", "12 labels");
  // Data whose size disagrees with the declared dimensions or type (libgiftiio would warn and
  // return a partly filled array), and external data files.
  const std::pair<std::string, std::string> edits[] = {
      {"Dim0=\"42\"", "Dim0=\"50\""},
      {"Dim0=\"42\"", "Dim0=\"40\""},
      {"DataType=\"NIFTI_TYPE_FLOAT32\"", "DataType=\"NIFTI_TYPE_FLOAT64\""},
      {"Encoding=\"GZipBase64Binary\"", "Encoding=\"Base64Binary\""},
      {"Encoding=\"GZipBase64Binary\"", "Encoding=\"ExternalFileBinary\""},
      {"Dimensionality=\"2\"", "Dimensionality=\"9\""}};
  const char* expected[] = {"holds 504 bytes of data but its dimensions and DataType declare 600",
                            "holds more than 480 bytes",
                            "declare 1008",
                            "bytes of data but its dimensions and DataType declare 504",
                            "ExternalFileBinary) is not supported",
                            "invalid Dimensionality \"9\""};
  for (int k = 0; k < 6; ++k) {
    std::string edited = xml;
    const std::size_t at = edited.find(edits[k].first);
    ASSERT_NE(at, std::string::npos) << edits[k].first;
    edited.replace(at, edits[k].first.size(), edits[k].second);
    put_bytes(tmp("edited.surf.gii"), edited);
    EXPECT_IO_ERROR(cio::read_surface(tmp("edited.surf.gii")), "edited.surf.gii: GIfTI data array 0", expected[k]);
  }
  const std::size_t tri = xml.find("NIFTI_INTENT_TRIANGLE");
  ASSERT_NE(tri, std::string::npos);
  xml.replace(tri, std::strlen("NIFTI_INTENT_TRIANGLE"), "NIFTI_INTENT_NONE");
  put_bytes(tmp("notri.surf.gii"), xml);
  EXPECT_IO_ERROR(cio::read_gifti_surface(tmp("notri.surf.gii")), "notri.surf.gii", "no TRIANGLE array");
}

// ---------------------------------------------------------------------------- real files

std::string cortex(const std::string& relative) { return fixtures::shared_data("cortex/" + relative); }

#define REQUIRE_DATA(path) \
  if ((path).empty()) GTEST_SKIP() << "shared cortical data not found under " << SHARED_DATA_DIR << "/cortex"

double max_abs_difference(const cio::Vertex_matrix& a, const cio::Vertex_matrix& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(CorticalIoRealData, Fsaverage5GiftiAgreesWithOffAndLabels) {
  const std::string gii = cortex("fsaverage5/white_left.gii.gz"), off = cortex("off/fsaverage5_lh_white.off");
  REQUIRE_DATA(gii);
  REQUIRE_DATA(off);
  const cio::Surface g = cio::read_surface(gii), o = cio::read_surface(off);
  EXPECT_EQ(g.number_of_vertices(), 10242u);
  EXPECT_EQ(g.number_of_faces(), 20480u);
  EXPECT_EQ(g.faces, o.faces);
  EXPECT_LT(max_abs_difference(g.vertices, o.vertices), 1e-4);
  for (const char* name : {"pial_left.gii.gz", "infl_left.gii.gz", "sphere_left.gii.gz"})
    EXPECT_EQ(cio::read_surface(cortex(std::string("fsaverage5/") + name)).number_of_vertices(), 10242u);
  cio::Per_vertex_options o10k;
  o10k.expected_vertices = 10242;
  const std::vector<double> sulc = cio::read_scalars(cortex("fsaverage5/sulc_left.gii.gz"), o10k);
  const std::vector<double> sulc_txt = cio::read_scalars(cortex("off/fsaverage5_lh.sulc.txt"), o10k);
  double worst = 0;
  for (std::size_t i = 0; i < sulc.size(); ++i) worst = std::max(worst, std::abs(sulc[i] - sulc_txt[i]));
  EXPECT_LT(worst, 1e-4);
  // The flat patch is open: reported, and refused where a closed surface is required.
  cio::Surface flat = cio::read_surface(cortex("fsaverage5/flat_left.gii.gz"));
  cio::Repair_options options;
  options.count_self_intersections = false;
  const cio::Repair_report r = cio::repair_surface(flat, options);
  EXPECT_FALSE(r.closed);
  EXPECT_GT(r.boundary_edges, 0u);
}

TEST(CorticalIoRealData, FsaverageAnnotationsCurvAndLabels) {
  const std::string annot = cortex("fsaverage/lh.aparc.annot");
  REQUIRE_DATA(annot);
  cio::Per_vertex_options full;
  full.expected_vertices = 163842;
  const cio::Labels aparc = cio::read_labels(annot, full);
  EXPECT_EQ(aparc.values, cio::read_labels(cortex("off/fsaverage_lh.aparc.txt"), full).values);
  EXPECT_EQ(aparc.table.find(0)->name, "unknown");
  const cio::Label_table names = cio::read_label_names(cortex("off/aparc_DK_names.txt"));
  for (const cio::Label_entry& e : names.entries) {
    ASSERT_NE(aparc.table.find(e.index), nullptr) << e.index;
    EXPECT_EQ(aparc.table.find(e.index)->name, e.name);
  }
  const cio::Labels a2009s = cio::read_labels(cortex("fsaverage/lh.aparc.a2009s.annot"), full);
  EXPECT_EQ(a2009s.values, cio::read_labels(cortex("off/fsaverage_lh.a2009s.txt"), full).values);
  // fsaverage5 = the first 10242 vertices.
  cio::Per_vertex_options first;
  first.first_values = 10242;
  EXPECT_EQ(cio::read_labels(annot, first).values, cio::read_labels(cortex("off/fsaverage5_lh.aparc.txt")).values);
  EXPECT_EQ(cio::read_labels(cortex("fsaverage/lh.aparc.a2009s.annot"), first).values,
            cio::read_labels(cortex("off/fsaverage5_lh.a2009s.txt")).values);
  // BrainSpace's fsa5 DK codes (lh then rh) agree at 96.7% of vertices (README).
  const cio::Labels bs = cio::read_labels(cortex("fsaverage5/aparc_fsa5_lh_rh.brainspace.csv"), first);
  const std::vector<int> fsa5 = cio::read_labels(annot, first).values;
  std::size_t agree = 0;
  for (std::size_t i = 0; i < fsa5.size(); ++i) agree += bs.values[i] == fsa5[i];
  EXPECT_NEAR(double(agree) / fsa5.size(), 0.967, 0.001);
  for (const char* name : {"lh.aparc.a2005s.annot", "lh.PALS_B12_Brodmann.annot", "lh.boggle.annot",
                           "rh.aparc.annot", "rh.aparc.a2009s.annot"})
    EXPECT_EQ(cio::read_labels(cortex(std::string("fsaverage/") + name), full).values.size(), 163842u) << name;

  const std::vector<double> sulc = cio::read_scalars(cortex("fsaverage/lh.sulc"), full);
  const std::vector<double> sulc_txt = cio::read_scalars(cortex("off/fsaverage_lh.sulc.txt"), full);
  double worst = 0;
  for (std::size_t i = 0; i < sulc.size(); ++i) worst = std::max(worst, std::abs(sulc[i] - sulc_txt[i]));
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(cio::read_scalars(cortex("fsaverage/lh.thickness"), full),
            cio::read_scalars(cortex("fsaverage/lh.thickness_fs4era.brainbrowser.gz"), full));
  const cio::Label_subset v1 = cio::read_freesurfer_label(cortex("fsaverage/lh.V1.label"), full);
  EXPECT_EQ(v1.vertices.size(), 4641u);
  EXPECT_EQ(v1.vertices.front(), 87737);
  for (const char* name : {"lh.MT.label", "lh.BA1.label", "lh.Medial_wall.label"})
    EXPECT_FALSE(cio::read_freesurfer_label(cortex(std::string("fsaverage/") + name), full).vertices.empty());
  // The MNE sample subject's annotation has its own vertex count.
  cio::Per_vertex_options sample;
  sample.expected_vertices = 155407;
  EXPECT_EQ(cio::read_labels(cortex("mne_sample_labels_only/lh.aparc.annot"), sample).values.size(), 155407u);
  EXPECT_EQ(cio::read_scalars(cortex("mne_sample_labels_only/lh.curv"), sample).size(), 155407u);
}

TEST(CorticalIoRealData, FsaverageWhiteRepairedForDiscreteGeometry) {
  const std::string path = cortex("fsaverage/lh.white_fs4era.brainbrowser.gz");
  REQUIRE_DATA(path);
  cio::Surface s = cio::read_surface(path);
  EXPECT_EQ(s.number_of_vertices(), 163842u);
  EXPECT_EQ(s.number_of_faces(), 327680u);
  const std::string off = cortex("off/fsaverage_lh_white_fs4era.off");
  if (!off.empty()) {
    const cio::Surface o = cio::read_surface(off);
    EXPECT_EQ(o.faces, s.faces);
    EXPECT_LT(max_abs_difference(o.vertices, s.vertices), 1e-4);
  }
  // fsaverage5 is its first 10242 vertices: 1.09 mm mean distance (README).
  const std::string fsa5 = cortex("off/fsaverage5_lh_white.off");
  if (!fsa5.empty()) {
    const cio::Surface f5 = cio::read_surface(fsa5);
    const double mean = (f5.vertices - s.vertices.topRows(10242)).rowwise().norm().mean();
    EXPECT_NEAR(mean, 1.09, 0.01);
  }
  const cio::Surface before = s;
  using CGAL::Surface_mesh_flows::Discrete_geometry;
  EXPECT_THROW(Discrete_geometry::from_mesh(to_surface_mesh(before), {true}), Invalid_input);
  const cio::Repair_report r = cio::repair_surface(s, {}, path);
  EXPECT_EQ(r.zero_area_faces, 2u);
  EXPECT_EQ(r.zero_area_faces_left, 0u);
  EXPECT_FALSE(r.displaced_vertices.empty());
  EXPECT_LT(r.max_displacement, 0.01);  // mm
  EXPECT_TRUE(r.vertex_indexing_kept());
  EXPECT_TRUE(r.reversed_faces.empty());
  EXPECT_FALSE(r.reversed_all);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.self_intersecting_pairs, 70u);
  EXPECT_EQ(s.faces, before.faces);
  EXPECT_EQ(s.number_of_vertices(), 163842u);
  const Discrete_geometry g = Discrete_geometry::from_mesh(to_surface_mesh(s), {true});
  EXPECT_GT(g.mass().minCoeff(), 0);
}

TEST(CorticalIoRealData, OnavgPialReorientedWithLabels) {
  const std::string path = cortex("onavg/onavg_ico32_lh_pial_aparc.mz3");
  REQUIRE_DATA(path);
  cio::Surface s = cio::read_surface(path);
  EXPECT_EQ(s.number_of_vertices(), 10242u);
  EXPECT_EQ(s.number_of_faces(), 20480u);
  const std::string off = cortex("off/onavg_ico32_lh_pial.off");
  if (!off.empty()) {
    EXPECT_LT(max_abs_difference(cio::read_surface(off).vertices, s.vertices), 1e-4);
    fixtures::Mesh mesh;
    EXPECT_FALSE(CGAL::IO::read_polygon_mesh(off, mesh));  // CGAL's mesh reader refuses it
  }
  cio::Labels labels = cio::read_labels(path);
  const int medial = static_cast<int>(std::count(labels.values.begin(), labels.values.end(), -1));
  EXPECT_GT(medial, 0);
  for (int& v : labels.values) v = v < 0 ? 0 : v;
  EXPECT_EQ(labels.values, cio::read_labels(cortex("off/onavg_ico32_lh.aparc.txt")).values);
  EXPECT_FALSE(consistently_oriented(s.faces));
  const cio::Repair_report r = cio::repair_surface(s, {}, path);
  EXPECT_TRUE(consistently_oriented(s.faces));
  EXPECT_EQ(s.number_of_vertices(), 10242u);
  EXPECT_TRUE(r.vertex_indexing_kept());
  EXPECT_GE(r.reversed_faces.size(), 1u);
  EXPECT_LE(r.reversed_faces.size(), 3u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.self_intersecting_pairs, 3u);
  EXPECT_NEAR(signed_volume(s), 396455, 5);  // README: outward, 396455 mm^3
  EXPECT_GT(CGAL::Surface_mesh_flows::Discrete_geometry::from_mesh(to_surface_mesh(s), {true}).mass().minCoeff(), 0);
}

TEST(CorticalIoRealData, HcpIcbmAndCivetSurfaces) {
  const std::string hcp = cortex("hcp_s1200_fsLR32k/S1200_midthickness_32k_lh.gii");
  REQUIRE_DATA(hcp);
  const cio::Surface h = cio::read_surface(hcp);
  EXPECT_EQ(h.number_of_vertices(), 32492u);
  EXPECT_EQ(h.number_of_faces(), 64980u);
  const cio::Surface ho = cio::read_surface(cortex("off/hcp_s1200_lh_midthickness_32k.off"));
  EXPECT_EQ(h.faces, ho.faces);
  EXPECT_LT(max_abs_difference(h.vertices, ho.vertices), 1e-4);
  cio::Per_vertex_options lh32k;
  lh32k.first_values = 32492;
  EXPECT_EQ(cio::read_labels(cortex("hcp_s1200_fsLR32k/aparc_fsLR32k_lh_rh.csv"), lh32k).values,
            cio::read_labels(cortex("off/hcp_s1200_lh.aparc.txt")).values);
  EXPECT_EQ(cio::read_surface(cortex("hcp_s1200_fsLR32k/fsLR_32k_lh_sphere.gii")).number_of_vertices(), 32492u);
  EXPECT_EQ(cio::read_surface(cortex("onavg/tpl-onavg_hemi-L_den-10k_sphere.surf.gii")).number_of_vertices(), 10242u);

  const cio::Surface icbm = cio::read_surface(cortex("icbm152_brainnet/BrainMesh_ICBM152.lh.mz3"));
  EXPECT_EQ(icbm.number_of_vertices(), 40962u);
  EXPECT_EQ(icbm.number_of_faces(), 81920u);
  const cio::Surface io = cio::read_surface(cortex("off/icbm152_brainnet_lh.off"));
  EXPECT_EQ(icbm.faces, io.faces);
  EXPECT_LT(max_abs_difference(icbm.vertices, io.vertices), 1e-4);
  cio::Per_vertex_options n40k;
  n40k.expected_vertices = 40962;
  EXPECT_EQ(cio::read_scalars(cortex("icbm152_brainnet/BrainMesh_ICBM152.lh.curv"), n40k).size(), 40962u);

  const cio::Surface civet = cio::read_surface(cortex("civet_brainbrowser/brain-surface.obj.gz"));
  EXPECT_EQ(civet.number_of_vertices(), 81924u);
  const cio::Surface lh = cio::first_vertices(civet, 40962);
  const cio::Surface lo = cio::read_surface(cortex("off/civet_brainbrowser_lh.off"));
  EXPECT_EQ(lh.number_of_faces(), 81920u);
  EXPECT_EQ(lh.faces, lo.faces);
  EXPECT_LT(max_abs_difference(lh.vertices, lo.vertices), 1e-4);
  cio::Per_vertex_options first;
  first.first_values = 40962;
  EXPECT_EQ(cio::read_labels(cortex("civet_brainbrowser/atlas-values.txt.gz"), first).values,
            cio::read_labels(cortex("off/civet_brainbrowser_lh.aal.txt")).values);
  cio::Per_vertex_options all;
  all.expected_vertices = 81924;
  EXPECT_EQ(cio::read_scalars(cortex("civet_brainbrowser/cortical-thickness.txt.gz"), all).size(), 81924u);
}

TEST(CorticalIoRealData, RealLabelsSurviveEveryLabelWriter) {
  const std::string annot = cortex("fsaverage/lh.aparc.a2009s.annot");
  REQUIRE_DATA(annot);
  Temp_dir tmp;
  const cio::Labels l = cio::read_labels(annot);
  cio::write_freesurfer_annot(tmp("lh.annot"), l);
  cio::write_gifti_labels(tmp("lh.label.gii"), l);
  for (const std::string name : {"lh.annot", "lh.label.gii"}) {
    const cio::Labels r = cio::read_labels(tmp(name));
    EXPECT_EQ(r.values, l.values) << name;
    ASSERT_EQ(r.table.entries.size(), l.table.entries.size()) << name;
    for (std::size_t k = 0; k < r.table.entries.size(); ++k) {
      EXPECT_EQ(r.table.entries[k].name, l.table.entries[k].name);
      EXPECT_EQ(r.table.entries[k].rgba, l.table.entries[k].rgba);
    }
  }
}

}  // namespace
