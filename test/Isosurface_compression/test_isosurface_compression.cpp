// SPDX-License-Identifier: LGPL-3.0-or-later
// Tests of the isosurface codec: arithmetic coder, sign octree, dual contouring,
// connectivity and geometry coding, progressive decoding, the stream container.
#include "Analytic_volumes.h"
#include "Volume_io.h"

#include <CGAL/Isosurface_compression/Codec.h>
#include <CGAL/Isosurface_compression/Sign_octree.h>
#include <CGAL/Isosurface_compression/Stream.h>
#include <CGAL/Isosurface_compression/dual_contouring.h>
#include <CGAL/Isosurface_compression/internal/Binary_arithmetic_coder.h>
#include <CGAL/Isosurface_compression/internal/Connectivity_coder.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include <zlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <type_traits>

namespace ic = CGAL::Isosurface_compression;
namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

namespace {

// ---------------------------------------------------------------- helpers

double entropy_bits(std::size_t zeros, std::size_t ones) {
  const double n = double(zeros + ones);
  double h = 0;
  for (double c : {double(zeros), double(ones)})
    if (c > 0) h -= c * std::log2(c / n);
  return h;
}

// Encodes bits[i] in context ctx[i], decodes, checks bit-exactness and that the decoder
// consumed exactly the encoded bytes; returns the byte count.
std::size_t round_trip(const std::vector<bool>& bits, const std::vector<unsigned>& ctx,
                       unsigned contexts) {
  std::vector<ic::internal::Adaptive_bit_model> enc_models(contexts), dec_models(contexts);
  ic::internal::Range_encoder enc;
  for (std::size_t i = 0; i < bits.size(); ++i) enc.encode(bits[i], enc_models[ctx[i]]);
  const std::vector<std::uint8_t> bytes = enc.finish();
  ic::internal::Range_decoder dec(bytes.data(), bytes.size());
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const bool b = dec.decode(dec_models[ctx[i]]);
    if (b != bits[i]) {
      ADD_FAILURE() << "bit " << i << " differs";
      return bytes.size();
    }
  }
  EXPECT_EQ(dec.bytes_read(), bytes.size());
  return bytes.size();
}

// Sum over contexts of the empirical entropy, in bits.
double context_entropy(const std::vector<bool>& bits, const std::vector<unsigned>& ctx,
                       unsigned contexts) {
  std::vector<std::size_t> z(contexts), o(contexts);
  for (std::size_t i = 0; i < bits.size(); ++i) (bits[i] ? o : z)[ctx[i]]++;
  double h = 0;
  for (unsigned c = 0; c < contexts; ++c) h += entropy_bits(z[c], o[c]);
  return h;
}

Mesh to_mesh(const ic::Triangle_soup& soup) {
  Mesh m;
  ic::to_polygon_mesh(soup, m);
  return m;
}

// Closed, manifold (after splitting the points of sub-voxel tunnels, at most
// `max_split_points` of them), outward oriented; optionally free of self-intersections.
void expect_valid_surface(const ic::Triangle_soup& soup, std::size_t max_split_points,
                          bool check_intersections) {
  ASSERT_FALSE(soup.triangles.empty());
  Mesh m;
  EXPECT_LE(ic::to_polygon_mesh(soup, m), max_split_points);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
  EXPECT_TRUE(CGAL::is_closed(m));
  std::size_t non_manifold = 0;
  for (auto v : m.vertices()) non_manifold += PMP::is_non_manifold_vertex(v, m);
  EXPECT_EQ(non_manifold, 0u);
  EXPECT_GT(PMP::volume(m), 0) << "surface is not outward oriented";
  if (check_intersections) EXPECT_FALSE(PMP::does_self_intersect(m));
}

// Root-mean-square and maximum distance from the vertices of a to the surface b.
std::pair<double, double> vertex_distances(const Mesh& a, const Mesh& b) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree(faces(b).first, faces(b).second, b);
  tree.accelerate_distance_queries();
  double sum = 0, worst = 0;
  for (auto v : a.vertices()) {
    const double d2 = tree.squared_distance(a.point(v));
    sum += d2;
    worst = std::max(worst, std::sqrt(d2));
  }
  return {std::sqrt(sum / double(a.number_of_vertices())), worst};
}

int euler_characteristic(const Mesh& m) {
  return int(m.number_of_vertices()) - int(m.number_of_edges()) + int(m.number_of_faces());
}

struct Shape {
  std::string name;
  ic::Scalar_grid volume;
};

std::vector<Shape> analytic_shapes() {
  return {{"sphere", test_volumes::sphere(40, 13.3)},
          {"torus", test_volumes::torus(48, 14.2, 5.1)},
          {"gyroid", test_volumes::gyroid(48, 14.0)}};
}

ic::Encoded_frame encode(const ic::Scalar_grid& v, double iso, ic::Inside inside,
                         ic::Encoder_options o = {}) {
  return ic::encode_frame(ic::Signed_field(v, iso, inside), iso, o);
}

// ---------------------------------------------------------------- arithmetic coder

TEST(ArithmeticCoder, RandomBitsEveryContextCountRoundTripNearEntropy) {
  std::mt19937 rng(7);
  for (unsigned contexts : {1u, 2u, 3u, 5u, 8u, 17u, 64u, 255u, 1024u}) {
    std::vector<double> p(contexts);
    std::uniform_real_distribution<double> u(0, 1);
    for (double& x : p) x = u(rng);
    const std::size_t n = 40000;
    std::vector<bool> bits(n);
    std::vector<unsigned> ctx(n);
    std::uniform_int_distribution<unsigned> pick(0, contexts - 1);
    for (std::size_t i = 0; i < n; ++i) {
      ctx[i] = pick(rng);
      bits[i] = u(rng) < p[ctx[i]];
    }
    const double bytes = double(round_trip(bits, ctx, contexts));
    const double h = context_entropy(bits, ctx, contexts);
    // Learning costs about (1/2) log2(count) + 1 bits per context (KT estimator).
    const double slack = contexts * (0.5 * std::log2(double(n) / contexts + 1) + 2) + 48;
    EXPECT_LE(8 * bytes, 1.01 * h + slack) << contexts << " contexts";
    EXPECT_GE(8 * bytes, 0.99 * h - 48) << contexts << " contexts";
  }
}

TEST(ArithmeticCoder, SkewedStreamsCostTheirEntropy) {
  std::mt19937 rng(11);
  for (double p1 : {0.5, 0.2, 0.05, 0.01, 1e-3, 1e-4, 0.0, 1.0}) {
    const std::size_t n = 200000;
    std::bernoulli_distribution b(p1);
    std::vector<bool> bits(n);
    for (std::size_t i = 0; i < n; ++i) bits[i] = b(rng);
    const std::vector<unsigned> ctx(n, 0);
    const double bytes = double(round_trip(bits, ctx, 1));
    const double h = context_entropy(bits, ctx, 1);
    // Constant streams: the estimate saturates once counts are halved; each halving (every
    // 4096 bits or so) costs about a bit.
    EXPECT_LE(8 * bytes, 1.01 * h + 0.002 * double(n) * (h == 0) + double(n) / 4096 + 80)
        << "p1 = " << p1;
  }
}

TEST(ArithmeticCoder, EmptyStreamAndTruncation) {
  ic::internal::Range_encoder enc;
  const auto empty = enc.finish();
  EXPECT_EQ(empty.size(), 5u);
  ic::internal::Range_decoder ok(empty.data(), empty.size());
  EXPECT_EQ(ok.bytes_read(), 5u);

  std::mt19937 rng(3);
  std::vector<bool> bits(5000);
  for (std::size_t i = 0; i < bits.size(); ++i) bits[i] = rng() & 1;
  ic::internal::Adaptive_bit_model m;
  ic::internal::Range_encoder e;
  for (bool b : bits) e.encode(b, m);
  const auto bytes = e.finish();
  for (std::size_t cut : {std::size_t(0), std::size_t(3), bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW(
        {
          ic::internal::Range_decoder d(bytes.data(), cut);
          ic::internal::Adaptive_bit_model md;
          for (std::size_t i = 0; i < bits.size(); ++i) d.decode(md);
        },
        ic::Corrupt_stream)
        << "cut at " << cut;
  }
}

TEST(Errors, ACorruptStreamIsTheLibrarysOneInvalidInputType) {
  static_assert(std::is_same_v<ic::Invalid_input, CGAL::Deformable_shape_analysis::Invalid_input>);
  // A truncated stream, caught by the handler every package's invalid input shares.
  const std::uint8_t bytes[] = {0x49, 0x53};
  bool caught = false;
  try {
    ic::read_stream(bytes, sizeof bytes);
  } catch (const CGAL::Deformable_shape_analysis::Invalid_input& e) {
    caught = dynamic_cast<const ic::Corrupt_stream*>(&e) != nullptr;
  }
  EXPECT_TRUE(caught);
}

TEST(ArithmeticCoder, IntegersRoundTrip) {
  std::mt19937 rng(5);
  std::vector<std::int32_t> values = {0, 1, -1, 2, -2, (1 << 24) - 1, -((1 << 24) - 1)};
  for (int i = 0; i < 20000; ++i) {
    const int bits = int(rng() % 25);
    std::int32_t v = std::int32_t(rng() & ((1u << bits) - 1));
    if (v >= (1 << 24)) v = (1 << 24) - 1;
    values.push_back(rng() & 1 ? -v : v);
  }
  ic::internal::Bit_encoder enc;
  ic::internal::Integer_models me;
  for (auto v : values) EXPECT_EQ(ic::internal::code_integer(enc, v, me), v);
  const auto bytes = enc.coder.finish();
  ic::internal::Bit_decoder dec{ic::internal::Range_decoder(bytes.data(), bytes.size())};
  ic::internal::Integer_models md;
  for (auto v : values) ASSERT_EQ(ic::internal::code_integer(dec, 0, md), v);
}

// ---------------------------------------------------------------- sign grid and octree

TEST(SignGrid, FillBoxMatchesPointwise) {
  std::mt19937 rng(1);
  ic::Sign_grid a(7), b(7);
  for (int it = 0; it < 200; ++it) {
    std::array<std::uint32_t, 3> lo, hi;
    for (int k = 0; k < 3; ++k) {
      lo[k] = rng() % a.size();
      hi[k] = lo[k] + rng() % (a.size() - lo[k]);
    }
    const bool v = rng() & 1;
    a.fill_box(lo, hi, v);
    for (std::uint32_t z = lo[2]; z <= hi[2]; ++z)
      for (std::uint32_t y = lo[1]; y <= hi[1]; ++y)
        for (std::uint32_t x = lo[0]; x <= hi[0]; ++x) b.set(x, y, z, v);
  }
  EXPECT_TRUE(a == b);
}

TEST(SignOctree, HeterogeneousCellsMatchDefinition) {
  for (unsigned seed = 0; seed < 4; ++seed) {
    const auto v = test_volumes::random_field(12, seed);
    const ic::Sign_grid g = ic::Signed_field(v, 0.8 - 0.5 * seed, ic::Inside::below).sign_grid();
    const ic::Sign_octree tree(g);
    for (int l = 0; l <= tree.depth(); ++l) {
      const std::uint32_t s = tree.cell_size(l);
      std::vector<ic::Cell_key> expected;
      for (std::uint32_t z = 0; z + s < g.size(); z += s)
        for (std::uint32_t y = 0; y + s < g.size(); y += s)
          for (std::uint32_t x = 0; x + s < g.size(); x += s) {
            bool in = false, out = false;
            for (std::uint32_t k = z; k <= z + s; ++k)
              for (std::uint32_t j = y; j <= y + s; ++j)
                for (std::uint32_t i = x; i <= x + s; ++i) (g.get(i, j, k) ? in : out) = true;
            if (in && out) expected.push_back(ic::cell_key(x, y, z));
          }
      EXPECT_EQ(tree.heterogeneous_cells(l), expected) << "level " << l;
    }
  }
}

TEST(SignGrid, InvalidVolumesAreRejected) {
  ic::Scalar_grid v = test_volumes::sphere(8, 3);
  ic::Scalar_grid nan = v;
  nan.values[17] = std::nanf("");
  EXPECT_THROW(ic::Signed_field(nan, 0, ic::Inside::below), ic::Invalid_input);
  ic::Scalar_grid short_values = v;
  short_values.values.pop_back();
  EXPECT_THROW(ic::Signed_field(short_values, 0, ic::Inside::below), ic::Invalid_input);
  ic::Scalar_grid zero = v;
  zero.dims[1] = 0;
  EXPECT_THROW(ic::Signed_field(zero, 0, ic::Inside::below), ic::Invalid_input);
  ic::Scalar_grid huge;
  huge.dims = {{600, 1, 1}};
  huge.values.assign(600, 0.f);
  EXPECT_THROW(ic::Signed_field(huge, 0, ic::Inside::below), ic::Invalid_input);
  EXPECT_THROW(ic::Signed_field(v, std::nan(""), ic::Inside::below), ic::Invalid_input);
}

// ---------------------------------------------------------------- dual contouring

TEST(DualContouring, AnalyticShapesAreClosedManifoldAndFreeOfSelfIntersections) {
  const std::map<std::string, int> expected_euler = {{"sphere", 2}, {"torus", 0}};
  for (const Shape& s : analytic_shapes()) {
    SCOPED_TRACE(s.name);
    const ic::Triangle_soup soup = ic::extract_isosurface(s.volume, 0, ic::Inside::below);
    expect_valid_surface(soup, 0, true);
    const Mesh m = to_mesh(soup);
    auto it = expected_euler.find(s.name);
    if (it != expected_euler.end()) EXPECT_EQ(euler_characteristic(m), it->second);
  }
}

TEST(DualContouring, GyroidHasManyComponentsAndHandles) {
  const ic::Triangle_soup soup =
      ic::extract_isosurface(test_volumes::gyroid(48, 14.0), 0, ic::Inside::below);
  const Mesh m = to_mesh(soup);
  std::vector<std::size_t> component(m.number_of_faces());
  const auto map = CGAL::make_property_map(component);
  const std::size_t components = PMP::connected_components(m, map);
  // A genus-g closed surface has Euler characteristic 2 - 2g per component.
  EXPECT_LT(euler_characteristic(m), 2 * int(components) - 8) << "no handles";
  EXPECT_GE(components, 1u);
}

TEST(DualContouring, VerticesLieOnTheSphere) {
  const double r = 13.3, c = 0.5 * 39 + 0.1;
  const ic::Triangle_soup soup =
      ic::extract_isosurface(test_volumes::sphere(40, r), 0, ic::Inside::below);
  double worst = 0;
  for (const auto& p : soup.points)
    worst = std::max(worst, std::abs(std::hypot(p[0] - c, p[1] - c, p[2] - c) - r));
  EXPECT_LT(worst, 0.05) << "voxels";
}

TEST(DualContouring, AnySignGridGivesAClosedManifold) {
  // Random sign grids are full of ambiguous cells: the patch rule must keep the mesh valid.
  for (unsigned seed = 0; seed < 6; ++seed) {
    const auto v = test_volumes::random_field(10, 100 + seed);
    const ic::Signed_field f(v, 0.6 * (double(seed) / 5 - 0.5), ic::Inside::below);
    const ic::Sign_grid g = f.sign_grid();
    const auto cells = ic::heterogeneous_grid_cells(g);
    expect_valid_surface(
        ic::internal::contour_cells(g, cells, 1, ic::internal::predicted_positions(g, cells, 1)),
        SIZE_MAX, false);
  }
}

// ---------------------------------------------------------------- connectivity

void expect_connectivity_round_trip(const ic::Sign_grid& g) {
  const ic::Sign_octree tree(g);
  ic::internal::Connectivity_streams streams;
  const auto cells = ic::internal::encode_connectivity(g, tree, streams);
  const ic::internal::Decoded_connectivity d = ic::internal::decode_connectivity(streams, g.exponent(), g.exponent());
  EXPECT_TRUE(d.signs == g) << "decoded sign grid differs";
  EXPECT_EQ(d.cells, cells);
  auto sorted = cells;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, tree.heterogeneous_cells(tree.depth()));
}

TEST(ConnectivityCoder, RandomGridsRoundTripBitExact) {
  for (unsigned seed = 0; seed < 8; ++seed)
    for (std::size_t n : {std::size_t(1), std::size_t(5), std::size_t(14), std::size_t(31)}) {
      const auto v = test_volumes::random_field(n, seed);
      expect_connectivity_round_trip(
          ic::Signed_field(v, -0.9 + 0.25 * seed, ic::Inside::below).sign_grid());
    }
}

TEST(ConnectivityCoder, AnalyticShapesRoundTripBitExact) {
  for (const Shape& s : analytic_shapes()) {
    SCOPED_TRACE(s.name);
    expect_connectivity_round_trip(ic::Signed_field(s.volume, 0, ic::Inside::below).sign_grid());
  }
}

TEST(ConnectivityCoder, SmoothSurfacesCostUnderOneBitPerVertex) {
  for (const Shape& s : analytic_shapes()) {
    const ic::Encoded_frame f = encode(s.volume, 0, ic::Inside::below);
    const double bpv = 8.0 * double(f.statistics.connectivity_bytes()) / double(f.statistics.vertices);
    EXPECT_LT(bpv, 1.0) << s.name;
  }
}

// ---------------------------------------------------------------- geometry

TEST(GeometryCoder, DecodedVerticesWithinTheQuantizationBound) {
  for (const Shape& s : analytic_shapes())
    for (double step : {1.0 / 256, 1.0 / 32, 1.0 / 8, 0.25})
    for (double factor : {1.0, 4.0, 16.0}) {
      if (step * factor > 1) continue;  // tangential steps above a voxel are refused
      SCOPED_TRACE(s.name + " step " + std::to_string(step) + " tangential factor " + std::to_string(factor));
      ic::Encoder_options o;
      o.normal_step = step;
      o.tangential_factor = factor;
      const ic::Encoded_frame f = encode(s.volume, 0, ic::Inside::below, o);
      const ic::Stream_header h = ic::stream_header(s.volume, ic::Inside::below);
      const ic::Decoded_frame d = ic::decode_frame(h, f.record);
      ASSERT_EQ(d.mesh.points, f.decoded_positions) << "decoder and encoder disagree";
      // The decoded triangles are exactly those of the uncompressed surface.
      const ic::Triangle_soup exact = ic::internal::contour_cells(
          f.signs, d.connectivity.cells, 1, f.exact_positions);
      EXPECT_EQ(d.mesh.triangles, exact.triangles);
      // Per-component bound in each vertex's local frame.
      std::size_t i = 0;
      double worst_n = 0, worst_t = 0;
      const auto cells = d.connectivity.cells;
      const auto normals =
          ic::internal::vertex_normals(f.signs, cells, ic::internal::Vertex_neighbourhoods(f.signs, cells));
      ic::internal::for_each_cell_vertex(
          f.signs, cells, 1,
          [&](std::size_t, const std::array<std::uint32_t, 3>&, unsigned config, unsigned p) {
            const auto fr = ic::internal::vertex_frame(config, p, normals[i]);
            const auto& a = f.exact_positions[i];
            const auto& b = d.mesh.points[i];
            ++i;
            auto comp = [&](const ic::internal::Vec3& axis) {
              return std::abs((a[0] - b[0]) * axis[0] + (a[1] - b[1]) * axis[1] +
                              (a[2] - b[2]) * axis[2]);
            };
            worst_n = std::max(worst_n, comp(fr.normal));
            worst_t = std::max({worst_t, comp(fr.tangent1), comp(fr.tangent2)});
          });
      // Along the normal: half a step plus the closed-loop correction.
      EXPECT_LE(worst_n, 0.5 * f.record.normal_step +
                             ic::internal::max_closed_loop_correction * f.record.tangential_step + 1e-9);
      EXPECT_LE(worst_t, 0.5 * f.record.tangential_step + 1e-9);
    }
}

TEST(GeometryCoder, ClosedLoopCoordinateMeetsTheTangentPlane) {
  using V = ic::internal::Vec3;
  const double s = 1 / std::sqrt(2.0);
  const V n{{0, 0, 1}}, m{{0, s, s}}, x{{0.1, 0.2, 0.3}};
  const double ts = 0.25, open_loop = x[2];
  // The line b + t n through a tangential position off x meets the plane through x.
  for (double dy : {-0.02, 0.0, 0.025}) {  // corrections -dy, within the clamp ts / 8
    const V b{{0.15, 0.2 + dy, 0}};
    const double t = ic::internal::closed_loop_normal_coordinate(x, b, n, m, open_loop, ts);
    const V p{{b[0], b[1], b[2] + t}};
    EXPECT_NEAR(ic::internal::dot(ic::internal::minus(p, x), m), 0, 1e-12) << dy;
  }
  // The correction is clamped, and the open-loop coordinate kept for planes nearly along
  // the line or an unknown normal.
  const V far{{0, 1.2, 0}};
  EXPECT_DOUBLE_EQ(ic::internal::closed_loop_normal_coordinate(x, far, n, m, open_loop, ts),
                   open_loop - ic::internal::max_closed_loop_correction * ts);
  const V steep{{0, std::sin(1.1), std::cos(1.1)}}, zero{{0, 0, 0}}, b{{0, 0.1, 0}};
  EXPECT_EQ(ic::internal::closed_loop_normal_coordinate(x, b, n, steep, open_loop, ts), open_loop);
  EXPECT_EQ(ic::internal::closed_loop_normal_coordinate(x, b, n, zero, open_loop, ts), open_loop);
}

TEST(GeometryCoder, ClosedLoopBringsDecodedVerticesCloserToTheTangentPlanes) {
  // On a sphere at tangential factor 8: the mean distance of the decoded vertices to the
  // exact surface's tangent planes (at the exact vertices, normal from the centre) is smaller
  // when the normal coordinates are closed-loop than when they are open-loop, r . n.
  const ic::Scalar_grid v = test_volumes::sphere(48, 16.3);
  const ic::Encoded_frame f = encode(v, 0, ic::Inside::below);
  ic::internal::Vec3 centre{{0, 0, 0}};
  for (const auto& p : f.exact_positions)
    for (int k = 0; k < 3; ++k) centre[k] += p[k] / double(f.exact_positions.size());
  const ic::internal::Quantization q{1.0 / 32, 8.0 / 32};
  auto mean_plane_distance = [&](const std::vector<ic::internal::Vec3>* closed_loop, std::size_t& bytes) {
    std::vector<ic::internal::Vec3> positions = f.exact_positions;
    ic::internal::Bit_encoder coder;
    ic::internal::code_geometry(coder, coder, f.signs, f.cells, ic::internal::Vertex_neighbourhoods(f.signs, f.cells),
                                q, ic::internal::Lloyd_quantizer(), ic::internal::No_prediction(), positions, nullptr,
                                closed_loop);
    bytes = coder.coder.finish().size();
    double sum = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      ic::internal::Vec3 u = ic::internal::minus(f.exact_positions[i], centre);
      const double length = std::sqrt(ic::internal::dot(u, u));
      for (double& c : u) c /= length;
      sum += std::abs(ic::internal::dot(ic::internal::minus(positions[i], f.exact_positions[i]), u));
    }
    return sum / double(positions.size());
  };
  const auto normals = ic::internal::surface_normals(f.signs, f.cells, f.exact_positions);
  std::size_t open_bytes = 0, closed_bytes = 0;
  const double open = mean_plane_distance(nullptr, open_bytes);
  const double closed = mean_plane_distance(&normals, closed_bytes);
  // (Measured: 0.0089 voxel open-loop, 0.0077 closed-loop, near the 1/128 voxel = a quarter
  // normal step of the normal quantization alone.)
  EXPECT_LT(closed, 0.9 * open) << "open loop " << open << ", closed loop " << closed;
  // At about the same rate (measured: within 2 %).
  EXPECT_LT(double(closed_bytes), 1.05 * double(open_bytes));
  // encode_frame codes closed-loop: its decoded positions are those of the closed loop.
  ic::Encoder_options o;
  o.tangential_factor = 8;
  const ic::Encoded_frame g = encode(v, 0, ic::Inside::below, o);
  std::vector<ic::internal::Vec3> positions = f.exact_positions;
  ic::internal::Bit_encoder coder;
  ic::internal::code_geometry(coder, coder, f.signs, f.cells, ic::internal::Vertex_neighbourhoods(f.signs, f.cells), q,
                              ic::internal::Lloyd_quantizer(), ic::internal::No_prediction(), positions, nullptr, &normals);
  EXPECT_EQ(g.decoded_positions, positions);
}

TEST(GeometryCoder, AveragedVertexNormalsAreCloserToTheSurfaceNormal) {
  // On a sphere the true normal at a vertex points away from the centre (the vertices' mean).
  const ic::Encoded_frame f = encode(test_volumes::sphere(64, 21.3), 0, ic::Inside::below);
  const auto normals =
      ic::internal::vertex_normals(f.signs, f.cells, ic::internal::Vertex_neighbourhoods(f.signs, f.cells));
  ic::internal::Vec3 centre{{0, 0, 0}};
  for (const auto& p : f.exact_positions)
    for (int k = 0; k < 3; ++k) centre[k] += p[k] / double(f.exact_positions.size());
  std::vector<double> table_angles, averaged_angles;
  std::size_t i = 0;
  ic::internal::for_each_cell_vertex(
      f.signs, f.cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>&, unsigned config, unsigned p) {
        ic::internal::Vec3 radial = ic::internal::minus(f.exact_positions[i], centre);
        const double length = std::sqrt(ic::internal::dot(radial, radial));
        for (double& x : radial) x /= length;
        auto angle = [&](const ic::internal::Vec3& n) {
          return std::acos(std::clamp(ic::internal::dot(n, radial), -1.0, 1.0)) * 180 / std::acos(-1.0);
        };
        table_angles.push_back(angle(ic::internal::cell_tables().frames[config][p].normal));
        averaged_angles.push_back(angle(normals[i]));
        ++i;
      });
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  EXPECT_GT(median(table_angles), 12.0);
  EXPECT_LT(median(averaged_angles), 6.0);
}

TEST(GeometryCoder, BadTangentialFactorsAreRefused) {
  const auto v = test_volumes::sphere(24, 7.3);
  const ic::Signed_field field(v, 0, ic::Inside::below);
  for (double factor : {0.5, 0.0, -4.0, std::nan(""), std::numeric_limits<double>::infinity(), 64.0}) {
    SCOPED_TRACE("tangential factor " + std::to_string(factor));
    ic::Encoder_options o;
    o.normal_step = 1.0 / 32;  // 64 x 1/32 = 2 voxels
    o.tangential_factor = factor;
    try {
      ic::encode_frame(field, 0, o);
      ADD_FAILURE() << "accepted";
    } catch (const ic::Invalid_input& e) {
      EXPECT_NE(std::string(e.what()).find("tangential"), std::string::npos) << e.what();
    }
  }
}

TEST(GeometryCoder, CoarserTangentialStepsCostFewerBytes) {
  const auto v = test_volumes::torus(48, 14.2, 5.1);
  std::size_t previous = SIZE_MAX;
  for (double factor : {1.0, 2.0, 4.0, 8.0, 32.0}) {
    ic::Encoder_options o;
    o.tangential_factor = factor;
    const std::size_t bytes = encode(v, 0, ic::Inside::below, o).statistics.geometry_bytes;
    EXPECT_LT(bytes, previous) << "tangential factor " << factor;
    previous = bytes;
  }
}

TEST(GeometryCoder, RateFallsAsTheStepGrows) {
  const auto v = test_volumes::torus(48, 14.2, 5.1);
  std::size_t previous = SIZE_MAX;
  for (double step : {1.0 / 512, 1.0 / 128, 1.0 / 32, 1.0 / 8}) {
    ic::Encoder_options o;
    o.normal_step = step;
    const std::size_t bytes = encode(v, 0, ic::Inside::below, o).statistics.geometry_bytes;
    EXPECT_LT(bytes, previous) << "step " << step;
    previous = bytes;
  }
}

TEST(GeometryCoder, BitsPerVertexTargetIsMet) {
  const auto v = test_volumes::sphere(40, 13.3);
  for (double bits : {6.0, 10.0, 16.0}) {
    ic::Encoder_options o;
    o.bits_per_vertex = bits;
    o.mode = ic::Coding_mode::frame_by_frame;
    const ic::Frame_statistics s = encode(v, 0, ic::Inside::below, o).statistics;
    const double bpv = 8.0 * double(s.connectivity_bytes() + s.geometry_bytes) / double(s.vertices);
    EXPECT_NEAR(bpv, bits, 0.1 * bits);
  }
}

// ---------------------------------------------------------------- progressive decoding

TEST(ProgressiveDecoding, EveryLevelIsValidAndApproachesTheFinalSurface) {
  for (const Shape& s : analytic_shapes()) {
    SCOPED_TRACE(s.name);
    const ic::Encoded_frame f = encode(s.volume, 0, ic::Inside::below);
    const ic::Stream_header h = ic::stream_header(s.volume, ic::Inside::below);
    const Mesh final_mesh = to_mesh(ic::decode_frame(h, f.record).mesh);
    double previous = std::numeric_limits<double>::infinity();
    for (int level = 0; level <= h.exponent; ++level) {
      const ic::Decoded_frame d = ic::decode_frame(h, f.record, level);
      if (d.mesh.triangles.empty()) continue;  // the coarsest lattices may miss the shape
      SCOPED_TRACE("level " + std::to_string(level));
      expect_valid_surface(d.mesh, s.name == "gyroid" ? SIZE_MAX : 0, false);
      const Mesh m = to_mesh(d.mesh);
      const double rms = std::max(vertex_distances(m, final_mesh).first,
                                  vertex_distances(final_mesh, m).first);
      EXPECT_LE(rms, previous);
      previous = rms;
    }
    EXPECT_LT(previous, 1e-9) << "the last level is the final surface";
  }
}

// ---------------------------------------------------------------- stream container

std::vector<std::uint8_t> small_stream() {
  static const ic::Scalar_grid v = test_volumes::torus(20, 5.5, 2.2);
  return ic::encode_isosurfaces({{&v, 0.0}, {&v, 0.7}}, ic::Inside::below).bytes;
}

void fix_checksum(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = ic::internal::crc32_of(b.data(), b.size() - 4);
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
}

TEST(Stream, RoundTripOfTwoFrames) {
  const ic::Scalar_grid v = test_volumes::torus(20, 5.5, 2.2);
  const auto bytes = ic::encode_isosurfaces({{&v, 0.0}, {&v, 0.7}}, ic::Inside::below).bytes;
  const ic::Stream_contents s = ic::read_stream(bytes.data(), bytes.size());
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[1].isovalue, 0.7);
  EXPECT_EQ(s.header.dims[0], 20u);
  const auto meshes = ic::decode_isosurfaces(bytes);
  ASSERT_EQ(meshes.size(), 2u);
  for (const auto& m : meshes) expect_valid_surface(m, 0, false);
  EXPECT_EQ(ic::write_stream(s), bytes);
}

TEST(Stream, EveryTruncationIsRejected) {
  const auto bytes = small_stream();
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(ic::read_stream(bytes.data(), n), ic::Corrupt_stream) << n << " bytes";
}

TEST(Stream, CorruptionsAreRejected) {
  const auto bytes = small_stream();
  auto bad = bytes;
  bad[0] = 'X';
  EXPECT_THROW(ic::read_stream(bad.data(), bad.size()), ic::Corrupt_stream);
  std::mt19937 rng(9);
  for (int it = 0; it < 200; ++it) {
    auto b = bytes;
    b[4 + rng() % (b.size() - 4)] ^= std::uint8_t(1 + rng() % 255);
    EXPECT_THROW(ic::read_stream(b.data(), b.size()), ic::Corrupt_stream);
  }
  for (int it = 0; it < 50; ++it) {
    std::vector<std::uint8_t> random(rng() % 200);
    for (auto& x : random) x = std::uint8_t(rng());
    EXPECT_THROW(ic::read_stream(random.data(), random.size()), ic::Corrupt_stream);
  }
}

TEST(Stream, OlderVersionsAreRefusedWithTheirVersion) {
  // A valid stream relabelled as version 4 (fixed-size motion blocks), 5 (no B-frames), 6
  // (the predicted tangential residuals in the static contexts) or 7 (B-frames without affine
  // leaves): refused, and the message names both versions.
  for (const std::uint16_t old : {4, 5, 6, 7}) {
    auto bytes = small_stream();
    std::memcpy(bytes.data() + 4, &old, 2);
    fix_checksum(bytes);
    try {
      ic::read_stream(bytes.data(), bytes.size());
      ADD_FAILURE() << "a version " << old << " stream was accepted";
    } catch (const ic::Corrupt_stream& e) {
      EXPECT_NE(std::string(e.what()).find("unsupported stream version " + std::to_string(old)), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("reads version 8"), std::string::npos) << e.what();
    }
  }
}

TEST(Stream, HostileHeadersWithValidChecksumsAreRejected) {
  const auto bytes = small_stream();
  // Offsets: magic 0, version 4, exponent 6, inside 7, dims 8, spacing 20, frames 44.
  auto exponent = bytes;
  exponent[6] = 30;
  auto dims = bytes;
  const std::uint32_t big = 0xFFFFFFFFu;
  std::memcpy(dims.data() + 8, &big, 4);
  auto frames = bytes;
  std::memcpy(frames.data() + 44, &big, 4);
  auto section = bytes;  // first section length of frame 0 at 48 + 1 + 24 + 4 + 1 = 78
  std::memcpy(section.data() + 78, &big, 4);
  for (auto* b : {&exponent, &dims, &frames, &section}) {
    fix_checksum(*b);
    EXPECT_THROW(ic::read_stream(b->data(), b->size()), ic::Corrupt_stream);
  }
}

TEST(Stream, CorruptSectionsNeverCrashTheDecoder) {
  // Mutated section bytes with a recomputed checksum: decoding throws or yields a mesh.
  const auto bytes = small_stream();
  std::mt19937 rng(13);
  const std::size_t sections_begin = 78 + 4 * 4;
  for (int it = 0; it < 300; ++it) {
    auto b = bytes;
    for (int k = 0; k < 1 + int(rng() % 4); ++k)
      b[sections_begin + rng() % (b.size() - 4 - sections_begin)] = std::uint8_t(rng());
    fix_checksum(b);
    try {
      const auto meshes = ic::decode_isosurfaces(b);
      EXPECT_EQ(meshes.size(), 2u);
    } catch (const ic::Corrupt_stream&) {
    }
  }
}

// ---------------------------------------------------------------- MetaImage volumes

namespace fs = std::filesystem;

// A fresh directory for the files of one test.
fs::path scratch_directory(const std::string& test) {
  const fs::path d = fs::temp_directory_path() / ("isocodec_" + test + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

std::string zlib_compress(const std::string& bytes) {
  uLongf size = compressBound(uLong(bytes.size()));
  std::string out(size, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size,
                     reinterpret_cast<const Bytef*>(bytes.data()), uLong(bytes.size())),
            Z_OK);
  out.resize(size);
  return out;
}

// Two frames of a 7x5x3 int16 volume, every sample distinct and exact in float.
struct Metaimage_volume {
  std::array<std::size_t, 3> dims{{7, 5, 3}};
  std::size_t frames = 2;
  std::vector<std::int16_t> samples;
  Metaimage_volume() {
    for (std::size_t i = 0; i < frames * dims[0] * dims[1] * dims[2]; ++i)
      samples.push_back(std::int16_t(int(i) * 97 - 9000));
  }
  std::string bytes() const {  // little-endian, as the host writes them
    return std::string(reinterpret_cast<const char*>(samples.data()), samples.size() * 2);
  }
  std::string header(const std::string& extra) const {
    return "ObjectType = Image\nNDims = 4\nDimSize = 7 5 3 2\nElementSpacing = 0.5 1 2 1\n"
           "ElementByteOrderMSB = False\nElementType = MET_SHORT\n" + extra;
  }
};

void expect_voxels(const std::vector<ic::Scalar_grid>& frames, const Metaimage_volume& v) {
  ASSERT_EQ(frames.size(), v.frames);
  std::size_t i = 0;
  for (const ic::Scalar_grid& f : frames) {
    EXPECT_EQ(f.dims, v.dims);
    EXPECT_EQ(f.spacing, (std::array<double, 3>{{0.5, 1, 2}}));
    ASSERT_EQ(f.values.size(), v.dims[0] * v.dims[1] * v.dims[2]);
    for (float x : f.values) ASSERT_EQ(x, float(v.samples[i++])) << "sample " << i - 1;
  }
}

TEST(MetaImage, EveryLayoutRoundTripsTheVoxelsExactly) {
  const fs::path d = scratch_directory("metaimage_layouts");
  const Metaimage_volume v;
  const std::string raw = v.bytes(), packed = zlib_compress(raw);
  const std::string compressed = "CompressedData = True\n";
  const std::string sized = compressed + "CompressedDataSize = " + std::to_string(packed.size()) + "\n";
  write_file(d / "volume.raw", raw);
  write_file(d / "volume.zraw", packed);
  const std::map<std::string, std::string> files = {
      {"raw.mhd", v.header("ElementDataFile = volume.raw\n")},
      {"compressed.mhd", v.header(sized + "ElementDataFile = volume.zraw\n")},
      {"compressed_unsized.mhd", v.header(compressed + "ElementDataFile = volume.zraw\n")},
      {"local.mha", v.header("ElementDataFile = LOCAL\n") + raw},
      {"compressed_local.mha", v.header(sized + "ElementDataFile = LOCAL\n") + packed},
      {"compressed_local_unsized.mha", v.header(compressed + "ElementDataFile = LOCAL\n") + packed},
      {"external.mha", v.header("ElementDataFile = volume.raw\n")},
      {"compressed_external.mha", v.header(sized + "ElementDataFile = volume.zraw\n")}};
  for (const auto& [name, contents] : files) {
    SCOPED_TRACE(name);
    write_file(d / name, contents);
    expect_voxels(isocodec::read_volume((d / name).string(), {}), v);
  }
  fs::remove_all(d);
}

// Reading `contents`, written to `file`, fails with a message that contains `reason`.
void expect_rejected(const fs::path& file, const std::string& contents, const std::string& reason) {
  write_file(file, contents);
  try {
    isocodec::read_volume(file.string(), {});
    ADD_FAILURE() << file << " was read";
  } catch (const isocodec::Bad_input& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos)
        << file << ": '" << e.what() << "' does not say '" << reason << "'";
  }
}

TEST(MetaImage, BadInputIsRejectedWithAClearMessage) {
  const fs::path d = scratch_directory("metaimage_bad");
  const Metaimage_volume v;
  const std::string raw = v.bytes(), packed = zlib_compress(raw);
  const std::string compressed = "CompressedData = True\n";
  auto local = [&](const std::string& keys, const std::string& data) {
    return v.header(compressed + keys + "ElementDataFile = LOCAL\n") + data;
  };
  auto size_key = [](std::size_t n) { return "CompressedDataSize = " + std::to_string(n) + "\n"; };
  const std::string cut = packed.substr(0, packed.size() / 2);
  expect_rejected(d / "truncated.mha", local("", cut), "truncated");
  expect_rejected(d / "truncated_sized.mha", local(size_key(packed.size()), cut), "CompressedDataSize");
  expect_rejected(d / "size_too_large.mha", local(size_key(packed.size() + 10), packed),
                  "CompressedDataSize");
  expect_rejected(d / "size_too_small.mha", local(size_key(packed.size() - 10), packed),
                  "CompressedDataSize");
  expect_rejected(d / "size_not_a_number.mha", local("CompressedDataSize = many\n", packed),
                  "CompressedDataSize");
  // Data of one frame where the header says two, and of three frames.
  expect_rejected(d / "short_data.mha", local("", zlib_compress(raw.substr(0, raw.size() / 2))),
                  "expands to " + std::to_string(raw.size() / 2) + " bytes");
  expect_rejected(d / "long_data.mha", local("", zlib_compress(raw + raw.substr(0, raw.size() / 2))),
                  "expands to more than");
  std::string corrupt = packed;
  for (std::size_t i = 2; i < corrupt.size(); i += 3) corrupt[i] = char(~corrupt[i]);
  expect_rejected(d / "corrupt.mha", local("", corrupt), "corrupt compressed data");
  expect_rejected(d / "not_zlib.mha", local("", raw), "corrupt compressed data");
  // A header claiming far more samples than its few compressed bytes can hold.
  expect_rejected(d / "hostile.mha",
                  "NDims = 3\nDimSize = 511 511 511\nElementType = MET_DOUBLE\n" + compressed +
                      "ElementDataFile = LOCAL\n" + zlib_compress("tiny"),
                  "cannot expand");
  std::string complex_type = v.header("ElementDataFile = LOCAL\n") + raw;
  complex_type.replace(complex_type.find("MET_SHORT"), 9, "MET_COMPLEX");
  expect_rejected(d / "complex.mha", complex_type, "ElementType");
  expect_rejected(d / "missing.mhd", v.header(compressed + "ElementDataFile = absent.zraw\n"),
                  "cannot open its data file");
  expect_rejected(d / "missing_raw.mhd", v.header("ElementDataFile = absent.raw\n"),
                  "cannot open its data file");
  // Header lines that are not what they claim.
  auto header = [&](const std::string& lines) { return lines + "ElementType = MET_SHORT\nElementDataFile = LOCAL\n" + raw; };
  expect_rejected(d / "repeated_key.mha", header("NDims = 3\nDimSize = 7 5 6\nDimSize = 7 5 3\n"),
                  "line 3: MetaImage key DimSize given twice");
  expect_rejected(d / "negative_dim.mha", header("NDims = 3\nDimSize = 7 -5 6\n"), "DimSize needs 3 whole numbers");
  expect_rejected(d / "extra_dim.mha", header("NDims = 3\nDimSize = 7 5 3 2\n"), "DimSize has more than NDims = 3 values");
  expect_rejected(d / "ndims_word.mha", header("NDims = 3abc\nDimSize = 7 5 6\n"), "NDims must be 3 or 4, got '3abc'");
  expect_rejected(d / "huge_dim.mha", header("NDims = 3\nDimSize = 7 5 99999999999999999999\n"), "DimSize needs 3 whole numbers");
  expect_rejected(d / "no_data_key.mha", "NDims = 3\nDimSize = 7 5 6\n", "lacks ElementDataFile");
  fs::remove_all(d);
}

// ---------------------------------------------------------------- real volumes

struct Real_volume {
  std::string file;
  std::vector<double> range_fractions;  // isovalues as fractions of the data range
  isocodec::Raw_layout raw;
};

std::vector<Real_volume> real_volumes() {
  const std::string d = std::string(SHARED_DATA_DIR) + "/volumes/";
  isocodec::Raw_layout iron;
  iron.dims = {{68, 68, 68}};
  iron.type = "uint8";
  iron.offset = 210;  // the legacy VTK header
  return {{d + "mri_static/HeadMRVolume.mhd", {0.2, 0.5}, {}},
          {d + "mri_static/avg152T1_RL_nifti.nii.gz", {0.25, 0.5}, {}},
          {d + "mri_static/chris_t1.nii.gz", {0.15, 0.4}, {}},
          {d + "mri_static/MNI152_2009_template.nii.gz", {0.2}, {}},
          {d + "mri_4d/pcasl.nii.gz", {0.3}, {}},
          {d + "sim_static/ironProt.vtk", {0.1, 0.4}, iron}};
}

TEST(RealVolumes, ConnectivityRoundTripBitExactAndGeometryBounded) {
  std::size_t tested = 0;
  for (const Real_volume& r : real_volumes()) {
    if (!std::filesystem::exists(r.file)) continue;
    SCOPED_TRACE(r.file);
    const std::vector<ic::Scalar_grid> frames = isocodec::read_volume(r.file, r.raw);
    ASSERT_FALSE(frames.empty());
    // 4-D volumes: the first and the last frame.
    for (std::size_t t : {std::size_t(0), frames.size() - 1}) {
      const ic::Scalar_grid& v = frames[t];
      const auto [lo, hi] = std::minmax_element(v.values.begin(), v.values.end());
      for (double fraction : r.range_fractions) {
        const double iso = *lo + fraction * (*hi - *lo);
        const ic::Signed_field field(v, iso, ic::Inside::above);
        if (v.values.size() > 4000000) {  // large heads: connectivity only
          expect_connectivity_round_trip(field.sign_grid());
          continue;
        }
        const ic::Encoded_frame f = ic::encode_frame(field, iso, {});
        const ic::Decoded_frame d =
            ic::decode_frame(ic::stream_header(v, ic::Inside::above), f.record);
        EXPECT_TRUE(d.connectivity.signs == f.signs);
        ASSERT_EQ(d.mesh.points.size(), f.exact_positions.size());
        // Half a step per frame axis, plus the closed-loop correction along the normal.
        const double ns = f.record.normal_step, ts = f.record.tangential_step;
        const double bound =
            std::sqrt(std::pow(0.5 * ns + ic::internal::max_closed_loop_correction * ts, 2) + 0.5 * ts * ts);
        double worst = 0;
        for (std::size_t i = 0; i < d.mesh.points.size(); ++i)
          worst = std::max(worst, std::sqrt(ic::internal::squared_distance(d.mesh.points[i],
                                                                           f.exact_positions[i])));
        EXPECT_LE(worst, bound + 1e-9);
        ++tested;
      }
      if (frames.size() == 1) break;
    }
  }
  if (tested == 0) GTEST_SKIP() << "no volume found under " << SHARED_DATA_DIR << "/volumes";
}

}  // namespace
