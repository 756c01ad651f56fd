// SPDX-License-Identifier: LGPL-3.0-or-later
// Tests of time-varying coding: squared-distance approximant, block motion estimation, the
// Lloyd quantizer, motion vector coding, P-frames (round trips, bounds, entry at I-frames,
// fallback to I-coding) and bad sequences and streams.
#include "Analytic_volumes.h"
#include "Generated_sequences.h"

#include <CGAL/Isosurface_compression/Codec.h>
#include <CGAL/Isosurface_compression/internal/Lloyd_quantizer.h>
#include <CGAL/Isosurface_compression/internal/Motion_coder.h>
#include <CGAL/Isosurface_compression/internal/Motion_estimation.h>
#include <CGAL/Isosurface_compression/internal/Squared_distance_approximant.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace ic = CGAL::Isosurface_compression;

namespace {

ic::Scalar_grid sphere_at(std::size_t n, const std::array<double, 3>& c, double radius) {
  return test_volumes::sample(n, n, n, [&](double x, double y, double z) {
    return std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2])) - radius;
  });
}

// The uncompressed dual-contouring surface of a signed-distance volume, lattice units.
struct Exact_surface {
  ic::Sign_grid signs;
  std::vector<ic::Cell_key> cells;
  std::vector<std::array<double, 3>> points;
  ic::Triangle_soup soup;
};

Exact_surface exact_surface(const ic::Scalar_grid& v, double isovalue, ic::Inside inside) {
  const ic::Signed_field f(v, isovalue, inside);
  Exact_surface s;
  s.signs = f.sign_grid();
  s.cells = ic::heterogeneous_grid_cells(s.signs);
  s.points = ic::qef_positions(f, s.signs, s.cells);
  s.soup = ic::internal::contour_cells(s.signs, s.cells, 1, s.points);
  return s;
}

std::vector<ic::Volume_frame> frames_of(const isocodec::Generated_sequence& s) {
  std::vector<ic::Volume_frame> out;
  for (const auto& v : s.volumes) out.push_back({&v, s.isovalue});
  return out;
}

ic::Encoder_options mode(ic::Coding_mode m, std::size_t gop = 0) {
  ic::Encoder_options o;
  o.mode = m;
  o.gop = gop;
  return o;
}

// Decodes every frame with a Sequence_decoder started at frame `first`.
std::vector<ic::Decoded_frame> decode_all(const std::vector<std::uint8_t>& bytes, std::size_t first = 0) {
  const ic::Stream_contents s = ic::read_stream(bytes.data(), bytes.size());
  ic::Sequence_decoder d(s.header);
  std::vector<ic::Decoded_frame> out;
  for (std::size_t i = first; i < s.frames.size(); ++i) out.push_back(d.decode(s.frames[i]));
  return out;
}

// The largest reconstruction errors of decoded vertices along the normal and the tangents
// of their frames (lattice units), against the exact dual-contouring positions.
struct Component_errors {
  double normal = 0, tangential = 0;
};

Component_errors component_errors(const ic::Signed_field& field, const ic::Decoded_frame& decoded) {
  const auto& c = decoded.connectivity;
  const auto exact = ic::qef_positions(field, c.signs, c.cells);
  const auto normals = ic::internal::vertex_normals(c.signs, c.cells, ic::internal::Vertex_neighbourhoods(c.signs, c.cells));
  Component_errors worst;
  std::size_t v = 0;
  ic::internal::for_each_cell_vertex(
      c.signs, c.cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>&, unsigned config, unsigned p) {
        const auto fr = ic::internal::vertex_frame(config, p, normals[v]);
        const auto d = ic::internal::minus(exact[v], decoded.mesh.points[v]);
        ++v;
        worst.normal = std::max(worst.normal, std::abs(ic::internal::dot(d, fr.normal)));
        worst.tangential = std::max(
            {worst.tangential, std::abs(ic::internal::dot(d, fr.tangent1)), std::abs(ic::internal::dot(d, fr.tangent2))});
      });
  return worst;
}

// What the stream's motion sections hold, read without the reference frames
// (Motion_statistics.h, `isocodec info`), equals what the encoder reported for each frame;
// leaves and their subsets are ordered. Returns the affine leaves of the P- and B-frames.
std::size_t expect_motion_statistics_as_encoded(const ic::Encoded_stream& e) {
  const ic::Stream_contents s = ic::read_stream(e.bytes.data(), e.bytes.size());
  EXPECT_EQ(s.frames.size(), e.frames.size());
  std::size_t affine_leaves = 0;
  for (std::size_t i = 0; i < s.frames.size() && i < e.frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i) + " (coding order)");
    const ic::Motion_statistics m = ic::motion_statistics(s.header, s.frames[i]);
    const ic::Frame_statistics& f = e.frames[i];
    EXPECT_EQ(m.blocks, f.blocks);
    EXPECT_EQ(m.predicted_blocks, f.predicted_blocks);
    EXPECT_EQ(m.backward_blocks, f.backward_blocks);
    EXPECT_EQ(m.bidirectional_blocks, f.bidirectional_blocks);
    EXPECT_EQ(m.affine_blocks, f.affine_blocks);
    EXPECT_LE(m.affine_leaves, m.motion_leaves);
    EXPECT_LE(m.motion_leaves, m.leaves);
    EXPECT_LE(m.leaves, m.blocks);
    EXPECT_LE(m.affine_leaves, m.affine_blocks);
    EXPECT_EQ(m.affine_leaves > 0, m.affine_blocks > 0);
    if (f.type == ic::Frame_type::intra) EXPECT_EQ(m.leaves, 0u);
    else EXPECT_GT(m.leaves, 0u);
    affine_leaves += m.affine_leaves;
  }
  return affine_leaves;
}

std::vector<std::uint8_t> with_checksum(std::vector<std::uint8_t> bytes) {
  const std::uint32_t crc = ic::internal::crc32_of(bytes.data(), bytes.size() - 4);
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  return bytes;
}

// ---------------------------------------------------------------- approximant, motion

TEST(SquaredDistanceApproximant, MatchesTheExactSquaredDistanceNearTheSurface) {
  const Exact_surface s = exact_surface(sphere_at(33, {{16.2, 15.9, 16.1}}, 9), 0, ic::Inside::below);
  ic::internal::Squared_distance_approximant d2(s.soup);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    // Points within a voxel of the surface: d2 is smooth there, the fit nearly exact.
    const auto& p = s.points[std::size_t(i) * 7 % s.points.size()];
    const Eigen::Vector3d y(p[0] + 1 + u(rng), p[1] + 1 + u(rng), p[2] + 1 + u(rng));
    const double exact = d2.squared_distance(y);
    const ic::internal::Quadratic_model m = d2.model(y);
    EXPECT_NEAR(m.value, exact, 0.05 + 0.05 * exact);
    // The gradient of d^2 = 2 d n has length 2 sqrt(d^2).
    EXPECT_NEAR(m.gradient.norm(), 2 * std::sqrt(exact), 0.25);
  }
  EXPECT_LT(d2.evaluated_samples(), std::size_t(20000)) << "the approximant is evaluated lazily";
}

TEST(MotionEstimation, RecoversASubVoxelTranslation) {
  const std::size_t n = 65;
  const std::array<double, 3> c{{30.1, 31.2, 32.3}};
  const Eigen::Vector3d moved(0.3, -0.2, 0.45);
  const Exact_surface before = exact_surface(sphere_at(n, c, 12), 0, ic::Inside::below);
  const Exact_surface after =
      exact_surface(sphere_at(n, {{c[0] + moved[0], c[1] + moved[1], c[2] + moved[2]}}, 12), 0, ic::Inside::below);
  ic::internal::Squared_distance_approximant d2(before.soup);
  for (unsigned block : {16u, 64u}) {
    SCOPED_TRACE("block size " + std::to_string(block));
    std::vector<ic::Cell_key> blocks;
    ic::internal::for_each_cell_vertex(after.signs, after.cells, 1,
                                       [&](std::size_t, const std::array<std::uint32_t, 3>& o, unsigned, unsigned) {
                                         blocks.push_back(ic::internal::block_of(o, block));
                                       });
    std::map<ic::Cell_key, std::size_t> members;
    for (ic::Cell_key b : blocks) ++members[b];
    ic::Motion_options o;
    o.block_size = o.min_block_size = block;
    const auto motion = ic::internal::estimate_block_motion(after.points, blocks, d2, o);
    std::size_t checked = 0;
    for (const auto& [key, m] : motion) {
      if (members[key] < 100) continue;  // a small corner of the sphere does not fix T
      EXPECT_TRUE(m.has_motion);
      EXPECT_LT((m.translation + moved).norm(), 0.05) << m.translation.transpose();
      ++checked;
    }
    EXPECT_GE(checked, 1u);
  }
}

TEST(MotionEstimation, FastMotionIsFoundByTheIntegerSearch) {
  const std::size_t n = 49;
  const Exact_surface before = exact_surface(sphere_at(n, {{20.3, 24.1, 23.7}}, 7), 0, ic::Inside::below);
  const Exact_surface after = exact_surface(sphere_at(n, {{23.1, 22.4, 24.9}}, 7), 0, ic::Inside::below);
  ic::internal::Squared_distance_approximant d2(before.soup);
  const std::vector<ic::Cell_key> one_block(after.points.size(), 0);
  ic::Motion_options o;
  o.block_size = o.min_block_size = 64;
  const auto motion = ic::internal::estimate_block_motion(after.points, one_block, d2, o);
  ASSERT_EQ(motion.size(), 1u);
  EXPECT_TRUE(motion.begin()->second.has_motion);
  EXPECT_LT((motion.begin()->second.translation + Eigen::Vector3d(2.8, -1.7, 1.2)).norm(), 0.05);
}

TEST(MotionEstimation, MotionOfSeventeenVoxelsIsFoundByTheHierarchicalSearchOnly) {
  // Known answer: a sphere of radius 7 moved by (17.2, -5.6, 9.1); the predictive search alone
  // (candidates 0 and no neighbours) stalls where the truncated cost is flat.
  const std::size_t n = 65;
  const Exact_surface before = exact_surface(sphere_at(n, {{16.3, 34.1, 20.7}}, 7), 0, ic::Inside::below);
  const Exact_surface after = exact_surface(sphere_at(n, {{33.5, 28.5, 29.8}}, 7), 0, ic::Inside::below);
  ic::internal::Squared_distance_approximant d2(before.soup);
  const std::vector<ic::Cell_key> one_block(after.points.size(), 0);
  ic::Motion_options o;
  o.block_size = o.min_block_size = 64;
  const Eigen::Vector3d moved(17.2, -5.6, 9.1);
  for (bool hierarchical : {true, false}) {
    SCOPED_TRACE(hierarchical);
    o.hierarchical_search = hierarchical;
    const auto motion = ic::internal::estimate_block_motion(after.points, one_block, d2, o);
    ASSERT_EQ(motion.size(), 1u);
    const double error = (motion.begin()->second.translation + moved).norm();
    if (hierarchical) {
      EXPECT_TRUE(motion.begin()->second.has_motion);
      EXPECT_LT(error, 0.05);
    } else {
      EXPECT_FALSE(motion.begin()->second.has_motion);
      EXPECT_GT(error, 1.0);
    }
  }
}

// ---------------------------------------------------------------- quantizer, motion coder

TEST(LloydQuantizer, LevelsAreTheCentroidsAndStayInTheirIntervals) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1.5);
  std::vector<double> e;
  for (int i = 0; i < 20000; ++i) e.push_back(g(rng));
  const ic::internal::Lloyd_quantizer q = ic::internal::Lloyd_quantizer::fit(e);
  for (long k = 1; k <= ic::internal::Lloyd_quantizer::levels; ++k) {
    double sum = 0;
    std::size_t count = 0;
    for (double x : e)
      if (ic::internal::Lloyd_quantizer::index(x) == k) {
        sum += x;
        ++count;
      }
    ASSERT_GT(count, 0u);
    EXPECT_NEAR(q.reconstruct(k), sum / double(count), 0.02);  // fit pools both signs
    EXPECT_LT(q.reconstruct(k), double(k)) << "a peaked distribution's centroid lies inside";
    EXPECT_NEAR(q.reconstruct(-k), -q.reconstruct(k), 1e-12);
  }
  for (double x : e) EXPECT_LT(std::abs(x - q.reconstruct(ic::internal::Lloyd_quantizer::index(x))), 1.0);
  EXPECT_EQ(q.reconstruct(0), 0.0);
  EXPECT_EQ(q.reconstruct(9), 9.0);
}

TEST(MotionCoder, RandomFieldsRoundTrip) {
  // Random unit blocks, random octree partitions of their macroblocks (0, 1 and 2 split
  // levels), one random vector (or none) per leaf and reference (P-frames: one reference;
  // B-frames: two, all four modes): the decoder recovers every unit's motion.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const unsigned split_levels = unsigned(trial % 3), references = 1 + unsigned(trial / 30);
    std::vector<ic::Cell_key> blocks;
    for (std::uint32_t z = 0; z < 12; ++z)
      for (std::uint32_t y = 0; y < 12; ++y)
        for (std::uint32_t x = 0; x < 12; ++x)
          if (rng() % 3 == 0) blocks.push_back(ic::cell_key(x, y, z));
    // A leaf per unit: the coarsest level at which a random per-node coin says "leaf".
    std::map<std::array<std::uint32_t, 4>, bool> leaf_here;
    std::map<std::array<std::uint32_t, 4>, ic::internal::Block_vectors> leaf_motion;
    std::uniform_int_distribution<std::int32_t> c(-300, 300);
    std::vector<ic::internal::Block_vectors> motion(blocks.size());
    std::vector<std::uint8_t> levels(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const auto u = ic::cell_origin(blocks[i]);
      unsigned level = split_levels;
      for (; level > 0; --level) {
        const std::array<std::uint32_t, 4> node{{u[0] >> level, u[1] >> level, u[2] >> level, level}};
        const auto it = leaf_here.try_emplace(node, rng() % 2 == 0).first;
        if (it->second) break;
      }
      const std::array<std::uint32_t, 4> node{{u[0] >> level, u[1] >> level, u[2] >> level, level}};
      auto [it, inserted] = leaf_motion.try_emplace(node);
      for (unsigned r = 0; r < references && inserted; ++r)
        if (rng() % 4 != 0) it->second[r] = std::array<std::int32_t, 3>{{c(rng), c(rng), c(rng)}};
      motion[i] = it->second;
      levels[i] = std::uint8_t(level);
    }
    const auto bytes = ic::internal::encode_motion(blocks, split_levels, references, motion, levels, 1000);
    EXPECT_EQ(ic::internal::decode_motion(bytes, blocks, split_levels, references, 1000), motion);
    if (!blocks.empty() && std::any_of(motion.begin(), motion.end(), [](const auto& m) { return m[0] && (*m[0])[0] > 100; }))
      EXPECT_THROW(ic::internal::decode_motion(bytes, blocks, split_levels, references, 100), ic::Corrupt_stream);
  }
}

TEST(MotionCoder, AffineLeavesRoundTrip) {
  // P- and B-frame fields over random octree partitions (1 and 2 split levels) whose leaves of
  // two units or more carry, per reference they have a vector for, a random affine part or
  // none: the decoder recovers every unit's vectors, affine parts and leaf level; leaves of
  // one unit and references without a vector have none.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const unsigned split_levels = 1 + unsigned(trial % 2), references = 1 + unsigned(trial / 20);
    std::vector<ic::Cell_key> blocks;
    for (std::uint32_t z = 0; z < 8; ++z)
      for (std::uint32_t y = 0; y < 8; ++y)
        for (std::uint32_t x = 0; x < 8; ++x)
          if (rng() % 2 == 0) blocks.push_back(ic::cell_key(x, y, z));
    std::map<std::array<std::uint32_t, 4>, std::pair<ic::internal::Block_vectors, ic::internal::Block_affine_parts>>
        leaves;
    std::map<std::array<std::uint32_t, 4>, bool> leaf_here;
    std::uniform_int_distribution<std::int32_t> c(-300, 300);
    std::vector<ic::internal::Block_vectors> motion(blocks.size());
    std::vector<std::uint8_t> levels(blocks.size());
    ic::internal::Block_gradients gradients;
    gradients.gradient.resize(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const auto u = ic::cell_origin(blocks[i]);
      unsigned level = split_levels;
      for (; level > 0; --level) {
        const std::array<std::uint32_t, 4> node{{u[0] >> level, u[1] >> level, u[2] >> level, level}};
        if (leaf_here.try_emplace(node, rng() % 2 == 0).first->second) break;
      }
      const std::array<std::uint32_t, 4> node{{u[0] >> level, u[1] >> level, u[2] >> level, level}};
      auto [it, inserted] = leaves.try_emplace(node);
      for (unsigned r = 0; r < references && inserted; ++r) {
        if (rng() % 4 == 0) continue;
        it->second.first[r] = std::array<std::int32_t, 3>{{c(rng), c(rng), c(rng)}};
        if (level > 0 && rng() % 2 == 0) {
          std::array<std::int32_t, 9> g;
          for (auto& x : g) x = c(rng);
          it->second.second[r] = g;
        }
      }
      motion[i] = it->second.first;
      gradients.gradient[i] = it->second.second;
      levels[i] = std::uint8_t(level);
    }
    ic::internal::Block_gradients coded = gradients;
    const auto bytes = ic::internal::encode_motion(blocks, split_levels, references, motion, levels, 1000, &coded);
    ic::internal::Block_gradients decoded;
    EXPECT_EQ(ic::internal::decode_motion(bytes, blocks, split_levels, references, 1000, &decoded), motion);
    EXPECT_EQ(decoded.gradient, coded.gradient);
    EXPECT_EQ(decoded.leaf_level, coded.leaf_level);
    std::array<std::size_t, 2> affine{{0, 0}};
    for (std::size_t i = 0; i < blocks.size(); ++i)
      for (unsigned r = 0; r < 2; ++r) {
        affine[r] += decoded.gradient[i][r].has_value();
        if (decoded.gradient[i][r]) {
          EXPECT_GT(decoded.leaf_level[i], 0) << "a unit leaf is never affine";
          EXPECT_TRUE(motion[i][r].has_value());
        }
      }
    EXPECT_GT(affine[0], 0u);
    if (references == 2) EXPECT_GT(affine[1], 0u);
    if (references == 1) EXPECT_EQ(affine[1], 0u);
  }
}

TEST(MotionCoder, SplittingPaysForBlocksMovingDifferently) {
  // One 16^3 macroblock of 4^3 units whose halves (two half-planes) move oppositely by 0.6
  // voxel: the estimation splits it (the children's vectors cost less than the residuals of one
  // vector) and recovers both motions.
  const std::size_t n = 33;
  auto slab = [&](double shift_low, double shift_high) {
    return test_volumes::sample(n, n, n, [&](double x, double, double z) {
      return z - 10.3 - (x < 8 ? shift_low : shift_high);
    });
  };
  const Exact_surface before = exact_surface(slab(0, 0), 0, ic::Inside::below);
  const Exact_surface after = exact_surface(slab(0.6, -0.6), 0, ic::Inside::below);
  ic::internal::Squared_distance_approximant d2(before.soup);
  std::vector<ic::Cell_key> units;
  std::vector<ic::internal::Vec3> points;
  ic::internal::for_each_cell_vertex(after.signs, after.cells, 1,
                                     [&](std::size_t i, const std::array<std::uint32_t, 3>& o, unsigned, unsigned) {
                                       // The two half-planes only (not the step between them nor
                                       // where the inside meets the volume's faces).
                                       const auto& p = after.points[i];
                                       if (o[0] >= 16 || o[1] >= 16 || std::abs(p[0] - 8) < 1.5 || p[0] < 1.5 ||
                                           p[1] < 1.5 || std::abs(p[2] - 10.3) > 2)
                                         return;
                                       units.push_back(ic::internal::block_of(o, 4));
                                       points.push_back(after.points[i]);
                                     });
  ic::Motion_options o;  // 16^3 macroblocks split down to 4^3
  const auto motion = ic::internal::estimate_block_motion(points, units, d2, o);
  for (const auto& [key, m] : motion) {
    const auto u = ic::cell_origin(key);
    SCOPED_TRACE(std::to_string(u[0]) + " " + std::to_string(u[1]) + " " + std::to_string(u[2]));
    EXPECT_TRUE(m.has_motion);
    EXPECT_LT(m.size, 16u) << "the macroblock is split";
    EXPECT_NEAR(m.translation[2], u[0] < 2 ? -0.6 : 0.6, 0.05) << m.translation.transpose();
  }
  EXPECT_FALSE(motion.empty());
}

// ---------------------------------------------------------------- P-frames

TEST(TimeVarying, DeformingSequencesMoveTheirStatedSpeedAndMerge) {
  // Known answer: every ball centre moves 2, 4 or 8 voxels (of 129^3) per frame, on a chord of
  // its orbit, and the balls' long-range fields make fewer components than balls at some frame.
  for (double speed : {2.0, 4.0, 8.0}) {
    SCOPED_TRACE(speed);
    for (std::size_t f = 0; f < 6; ++f) {
      const auto a = isocodec::internal::deforming_balls_at(speed, f), b = isocodec::internal::deforming_balls_at(speed, f + 1);
      for (std::size_t i = 0; i < a.size(); ++i) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (a[i].centre[k] - b[i].centre[k]) * (a[i].centre[k] - b[i].centre[k]);
        EXPECT_NEAR(128 * std::sqrt(d2), speed, 0.01 * speed);
      }
    }
  }
  const auto seq = isocodec::generate_sequence("deforming-8", 33, 12);
  std::size_t fewest = 4;
  for (const auto& v : seq.volumes) {
    const ic::Triangle_soup s = ic::extract_isosurface(v, seq.isovalue, seq.inside);
    // Components by union-find over the triangles.
    std::vector<std::uint32_t> parent(s.points.size());
    for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto find = [&](std::uint32_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (const auto& t : s.triangles) {
      parent[find(t[1])] = find(t[0]);
      parent[find(t[2])] = find(t[0]);
    }
    std::size_t components = 0;
    for (std::uint32_t i = 0; i < parent.size(); ++i) components += find(i) == i;
    fewest = std::min(fewest, components);
  }
  EXPECT_LT(fewest, 4u);
}

// Frame i of a decoded sequence: connectivity bit-exact, triangles those of the exact
// contouring, normal components within a step (predicted from a reference, Lloyd levels) or
// half a step (static) plus the closed-loop correction, tangential ones within half their step.
template <class Sequence>
void expect_exact_connectivity_and_bounded_geometry(const Sequence& seq, std::size_t i, const ic::Decoded_frame& decoded,
                                                    const ic::Frame_statistics& coded) {
  const Exact_surface e = exact_surface(seq.volumes[i], seq.isovalue, seq.inside);
  ASSERT_TRUE(decoded.connectivity.signs == e.signs) << "connectivity is not bit-exact";
  const ic::Signed_field field(seq.volumes[i], seq.isovalue, seq.inside);
  const auto& cells = decoded.connectivity.cells;
  EXPECT_EQ(decoded.mesh.triangles,
            ic::internal::contour_cells(e.signs, cells, 1, ic::qef_positions(field, e.signs, cells)).triangles);
  const bool predicted = coded.type != ic::Frame_type::intra;
  const double ns = coded.normal_step, ts = coded.tangential_step;
  const Component_errors worst = component_errors(field, decoded);
  EXPECT_LE(worst.normal, (predicted ? 1.0 : 0.5) * ns + ic::internal::max_closed_loop_correction * ts + 1e-9);
  EXPECT_LE(worst.tangential, 0.5 * ts + 1e-9);
}

TEST(TimeVarying, ConnectivityBitExactAndGeometryWithinTheBoundEveryFrame) {
  // Every motion model: variable blocks (the default), fixed 8^3 blocks, the predictive
  // search alone; on slow blobs, the advected level set and fast deforming metaballs.
  struct Model {
    const char* name;
    unsigned block, smallest;
    bool hierarchical;
  };
  for (const Model model : {Model{"variable", 16, 4, true}, Model{"fixed", 8, 8, true}, Model{"predictive", 16, 4, false}})
  for (const std::string name : {"merging", "advected", "deforming-8"}) {
    if (std::string(model.name) != "variable" && name != "deforming-8") continue;
    SCOPED_TRACE(name + " " + model.name);
    const auto seq = isocodec::generate_sequence(name, 65, name == "deforming-8" ? 4 : 5);
    ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction);
    options.motion.block_size = model.block;
    options.motion.min_block_size = model.smallest;
    options.motion.hierarchical_search = model.hierarchical;
    const ic::Encoded_stream s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
    const auto decoded = decode_all(s.bytes);
    std::size_t p_frames = 0;
    for (std::size_t i = 0; i < decoded.size(); ++i) {
      SCOPED_TRACE("frame " + std::to_string(i));
      p_frames += s.frames[i].type == ic::Frame_type::predicted;
      expect_exact_connectivity_and_bounded_geometry(seq, i, decoded[i], s.frames[i]);
    }
    EXPECT_GE(p_frames, 2u) << "the moving blobs are predicted";
  }
}

// A ball sheared and stretched a little more in every frame (x' = x + 0.06 t y, z' = (1 +
// 0.05 t) z about the centre), 65^3.
isocodec::Generated_sequence sheared_ball(int frames) {
  isocodec::Generated_sequence seq{"sheared", {}, 0, ic::Inside::below};
  const int n = 65;
  for (int t = 0; t < frames; ++t) {
    ic::Scalar_grid g;
    g.dims = {{std::size_t(n), std::size_t(n), std::size_t(n)}};
    g.values.resize(std::size_t(n) * n * n);
    const double c = 0.5 * (n - 1), shear = 0.06 * t, stretch = 1 + 0.05 * t;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          // The inverse map of the deformation, then the distance to a ball of radius 18.
          const double z = (k - c) / stretch, y = j - c, x = i - c - shear * y;
          g.values[std::size_t(i) + std::size_t(n) * (std::size_t(j) + std::size_t(n) * std::size_t(k))] =
              float(std::sqrt(x * x + y * y + z * z) - 18);
        }
    seq.volumes.push_back(std::move(g));
  }
  return seq;
}

TEST(TimeVarying, AffineLeavesRoundTripOnAShearedShapeAndBeatTranslations) {
  // The sheared ball: P-frames use affine leaves, every frame's connectivity is
  // bit-exact and its geometry within the bound, and the stream is smaller than with
  // translations only.
  const auto seq = sheared_ball(5);
  ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction);
  const ic::Encoded_stream s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  const auto decoded = decode_all(s.bytes);
  std::size_t affine = 0;
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    affine += s.frames[i].affine_blocks;
    expect_exact_connectivity_and_bounded_geometry(seq, i, decoded[i], s.frames[i]);
  }
  EXPECT_GT(affine, 0u) << "no affine leaf on a sheared shape";
  EXPECT_GT(expect_motion_statistics_as_encoded(s), 0u);
  options.motion.affine_motion = false;
  const ic::Encoded_stream translations = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  EXPECT_LT(s.bytes.size(), translations.bytes.size());
  for (const auto& f : translations.frames) EXPECT_EQ(f.affine_blocks, 0u);
  EXPECT_EQ(expect_motion_statistics_as_encoded(translations), 0u);
}

// Decodes a stream from frame `first` (coding order) in display order.
std::vector<ic::Decoded_frame> decode_displayed(const std::vector<std::uint8_t>& bytes, std::size_t first = 0) {
  const ic::Stream_contents s = ic::read_stream(bytes.data(), bytes.size());
  ic::Sequence_decoder d(s.header);
  std::vector<ic::Decoded_frame> out;
  for (std::size_t i = first; i < s.frames.size(); ++i)
    for (ic::Decoded_frame& f : d.decode_in_display_order(s.frames[i])) out.push_back(std::move(f));
  for (ic::Decoded_frame& f : d.flush()) out.push_back(std::move(f));
  return out;
}

TEST(BFrames, RoundTripInDisplayOrderBitExactAndWithinTheBound) {
  // 1, 2 and 3 B-frames (with and without forced I-frames): each reference frame is coded
  // before the B-frames displayed before it; decoded in display order, every frame has the
  // encoder's exact connectivity and triangles and vertices within their quantization bound,
  // and the B-frames use both references.
  for (const std::string name : {"merging", "deforming-4"})
    for (std::size_t b : {1, 2, 3}) {
      SCOPED_TRACE(name + ", " + std::to_string(b) + " B-frames");
      const auto seq = isocodec::generate_sequence(name, 65, 7);
      ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction, b == 2 ? 4 : 0);
      options.b_frames = b;
      const ic::Encoded_stream s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
      const std::vector<std::size_t> order = ic::coding_order(seq.volumes.size(), options);
      const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
      EXPECT_EQ(ic::display_indices(c.frames), order);
      std::vector<const ic::Frame_statistics*> shown(seq.volumes.size());
      std::size_t b_frames = 0, bidirectional = 0;
      for (std::size_t k = 0; k < s.frames.size(); ++k) {
        EXPECT_EQ(s.frames[k].display_index, order[k]);
        EXPECT_EQ(s.frames[k].reference, c.frames[k].reference);
        EXPECT_EQ(s.frames[k].reference, ic::is_reference_frame(order[k], order.size(), options));
        shown[order[k]] = &s.frames[k];
        b_frames += s.frames[k].type == ic::Frame_type::bidirectional;
        bidirectional += s.frames[k].bidirectional_blocks;
      }
      EXPECT_GE(b_frames, 2u);
      EXPECT_GT(bidirectional, 0u);
      const auto decoded = decode_displayed(s.bytes);
      ASSERT_EQ(decoded.size(), seq.volumes.size());
      for (std::size_t i = 0; i < decoded.size(); ++i) {
        SCOPED_TRACE("frame " + std::to_string(i));
        expect_exact_connectivity_and_bounded_geometry(seq, i, decoded[i], *shown[i]);
      }
    }
}

TEST(BFrames, AffineLeavesRoundTripOnAShearedShape) {
  // 1 and 2 B-frames on the sheared ball: B-frames use affine leaves, and every frame, decoded
  // in display order, has the exact connectivity and triangles and its vertices within their
  // quantization bound.
  const auto seq = sheared_ball(7);
  for (std::size_t b : {1, 2}) {
    SCOPED_TRACE(std::to_string(b) + " B-frames");
    ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction);
    options.b_frames = b;
    const ic::Encoded_stream s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
    std::vector<const ic::Frame_statistics*> shown(seq.volumes.size());
    std::size_t affine = 0;
    for (const ic::Frame_statistics& f : s.frames) {
      shown[f.display_index] = &f;
      if (f.type == ic::Frame_type::bidirectional) affine += f.affine_blocks;
    }
    EXPECT_GT(affine, 0u) << "no affine leaf in the B-frames of a sheared shape";
    EXPECT_GT(expect_motion_statistics_as_encoded(s), 0u);
    const auto decoded = decode_displayed(s.bytes);
    ASSERT_EQ(decoded.size(), seq.volumes.size());
    for (std::size_t i = 0; i < decoded.size(); ++i) {
      SCOPED_TRACE("frame " + std::to_string(i));
      expect_exact_connectivity_and_bounded_geometry(seq, i, decoded[i], *shown[i]);
    }
  }
}

TEST(BFrames, AffineLeavesNeverEnlargeADeformingSequence) {
  // The deforming metaballs at 8 voxels per frame with one B-frame between references: with
  // affine leaves (each P- and B-frame also coded with translations only, the smaller kept)
  // the stream is no larger than with translations only, and its B-frames are no larger.
  const auto seq = isocodec::generate_sequence("deforming-8", 65, 7);
  ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction);
  options.b_frames = 1;
  const ic::Encoded_stream affine = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  options.motion.affine_motion = false;
  const ic::Encoded_stream translations = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  auto b_frame_bytes = [](const ic::Encoded_stream& s) {
    std::size_t bytes = 0, count = 0;
    for (const ic::Frame_statistics& f : s.frames)
      if (!f.reference) bytes += f.section_bytes(), ++count;
    EXPECT_GE(count, 2u);
    return bytes;
  };
  EXPECT_LE(affine.bytes.size(), translations.bytes.size());
  EXPECT_LE(b_frame_bytes(affine), b_frame_bytes(translations));
  for (const auto& f : translations.frames) EXPECT_EQ(f.affine_blocks, 0u);
}

TEST(BFrames, DecodingFromAnIFrameSkipsTheBFramesDisplayedBeforeIt) {
  // gop 4, 2 B-frames, 9 frames: references 0 3 4 6 8 (I-frames 0 4 8), coding order
  // 0 3 1 2 4 6 5 8 7. Entering at an I-frame gives the full decode's frames from it on.
  const auto seq = isocodec::generate_sequence("splitting", 49, 9);
  ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction, 4);
  options.b_frames = 2;
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  EXPECT_EQ(ic::coding_order(9, options), (std::vector<std::size_t>{0, 3, 1, 2, 4, 6, 5, 8, 7}));
  const auto full = decode_displayed(s.bytes);
  const auto meshes = ic::decode_isosurfaces(s.bytes);
  ASSERT_EQ(full.size(), 9u);
  ASSERT_EQ(meshes.size(), 9u);
  for (const auto& [first, shown] : {std::pair<std::size_t, std::size_t>{4, 4}, {7, 8}}) {
    ASSERT_EQ(s.frames[first].type, ic::Frame_type::intra);
    const auto entered = decode_displayed(s.bytes, first);
    ASSERT_EQ(entered.size(), 9 - shown);
    for (std::size_t i = 0; i < entered.size(); ++i) {
      EXPECT_EQ(entered[i].mesh.points, full[shown + i].mesh.points);
      EXPECT_EQ(entered[i].mesh.triangles, full[shown + i].mesh.triangles);
    }
    EXPECT_EQ(ic::decode_isosurfaces(s.bytes, -1, first).size(), 9 - shown);
  }
}

TEST(BFrames, CorruptFrameOrdersCutAndMutatedBFramesAreRefused) {
  // 4 frames, 1 B-frame: coding order 0 2 1 3 (I, P, B, P).
  const auto seq = isocodec::generate_sequence("merging", 33, 4);
  ic::Encoder_options options = mode(ic::Coding_mode::motion_prediction);
  options.b_frames = 1;
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, options);
  const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
  ASSERT_EQ(c.frames[1].type, ic::Frame_type::predicted);
  ASSERT_EQ(c.frames[2].type, ic::Frame_type::bidirectional);
  ASSERT_FALSE(c.frames[2].reference);
  auto refused = [](ic::Stream_contents bad) {
    const auto bytes = ic::write_stream(bad);
    EXPECT_THROW(ic::read_stream(bytes.data(), bytes.size()), ic::Corrupt_stream);
  };
  ic::Stream_contents bad = c;
  bad.frames[2].reference = true;  // a B-frame as a reference frame
  refused(bad);
  bad = c;
  bad.frames[1].reference = false;  // a P-frame as a non-reference frame
  refused(bad);
  bad = c;
  std::swap(bad.frames[1], bad.frames[2]);  // a B-frame before the second reference frame
  refused(bad);
  // A B-frame needs both references in full; its coarse levels need neither.
  const int n = c.header.exponent;
  EXPECT_NO_THROW(ic::decode_frame(c.header, c.frames[2], n - 2));
  ic::Sequence_decoder d(c.header);
  const ic::Decoded_frame first = d.decode(c.frames[0]), second = d.decode(c.frames[1]);
  const ic::Reference_surface previous(first.connectivity.signs, first.connectivity.cells, first.mesh);
  const ic::Reference_surface next(second.connectivity.signs, second.connectivity.cells, second.mesh);
  EXPECT_THROW(ic::decode_frame(c.header, c.frames[2], -1, &previous), ic::Corrupt_stream);
  EXPECT_EQ(ic::decode_frame(c.header, c.frames[2], -1, &previous, &next).mesh.points,
            d.decode(c.frames[2]).mesh.points);
  // Cut streams: refused at every length.
  for (std::size_t cut = 0; cut < s.bytes.size(); cut += 1 + cut / 8) {
    std::vector<std::uint8_t> b(s.bytes.begin(), s.bytes.begin() + std::ptrdiff_t(cut));
    if (b.size() >= 8) {
      const std::uint32_t crc = ic::internal::crc32_of(b.data(), b.size() - 4);
      std::memcpy(b.data() + b.size() - 4, &crc, 4);
    }
    EXPECT_THROW(ic::read_stream(b.data(), b.size()), ic::Corrupt_stream) << cut << " bytes";
  }
  // Mutated B-frame sections (motion modes and vectors, residuals): refused or decoded to a
  // mesh of the declared size; the references are unaffected.
  const auto last = d.decode(c.frames[3]).mesh.points;
  std::mt19937 rng(5);
  for (int it = 0; it < 200; ++it) {
    bad = c;
    auto& section = bad.frames[2].sections[it % 2 ? 3 : 4 + it % 3];
    if (section.empty()) continue;
    for (int k = 0; k < 1 + int(rng() % 3); ++k) section[rng() % section.size()] ^= std::uint8_t(1u << (rng() % 8));
    ic::Sequence_decoder m(c.header);
    m.decode(bad.frames[0]);
    m.decode(bad.frames[1]);
    try {
      EXPECT_EQ(m.decode(bad.frames[2]).mesh.points.size(), bad.frames[2].vertex_count);
    } catch (const ic::Corrupt_stream&) {
    }
    EXPECT_EQ(m.decode(bad.frames[3]).mesh.points, last);
  }
}

TEST(TimeVarying, AShapeMovingRigidlyCostsLessThanFrameByFrame) {
  std::vector<ic::Scalar_grid> volumes;
  for (int f = 0; f < 5; ++f) volumes.push_back(sphere_at(49, {{20.1 + 0.7 * f, 22.2 - 0.4 * f, 23.3 + 0.2 * f}}, 10));
  std::vector<ic::Volume_frame> frames;
  for (const auto& v : volumes) frames.push_back({&v, 0});
  const auto ff = ic::encode_isosurfaces(frames, ic::Inside::below, mode(ic::Coding_mode::frame_by_frame));
  const auto mp = ic::encode_isosurfaces(frames, ic::Inside::below, mode(ic::Coding_mode::motion_prediction));
  for (std::size_t i = 1; i < mp.frames.size(); ++i) {
    EXPECT_EQ(mp.frames[i].type, ic::Frame_type::predicted);
    EXPECT_GT(mp.frames[i].predicted_vertices, mp.frames[i].vertices / 2);
    EXPECT_LT(mp.frames[i].section_bytes(), ff.frames[i].section_bytes());
  }
  EXPECT_EQ(mp.frames[0].section_bytes(), ff.frames[0].section_bytes());
}

// 64-bit FNV-1a of a stream: a fingerprint that pins its bytes.
std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

TEST(TimeVarying, StreamsOfAGeneratedSequenceArePinned) {
  // The bytes of these streams (I- and P-frames, the default options and a variant with fixed
  // blocks, the predictive search, normal-only vertex prediction and static P-frame
  // connectivity) were recorded before the codec's headers were split (version 5), again
  // at version 6 (B-frames), where they differed from version 5 in the version field only,
  // at version 7 (the predicted tangential residuals' own contexts, the encoder's rate
  // model predicting motion as the motion coder does, affine leaves) and at version 8 (B-frames'
  // affine leaves), where they differed from version 7 in the version field and the checksum
  // only. A refactoring must keep them; change the constants only together with a
  // stream_version bump (Stream.h).
  const auto seq = isocodec::generate_sequence("merging", 33, 4);
  ic::Encoder_options o;
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, o);
  ASSERT_EQ(s.frames[1].type, ic::Frame_type::predicted);
  EXPECT_EQ(s.bytes.size(), 2211u);
  EXPECT_EQ(fnv1a(s.bytes), 0xce57b40c25e8f2f6ull);
  o.normal_step = 1.0 / 16;
  o.motion.min_block_size = o.motion.block_size;
  o.motion.hierarchical_search = false;
  o.tangential_prediction = false;
  o.predicted_sign_contexts = false;
  const auto variant = ic::encode_isosurfaces(frames_of(seq), seq.inside, o);
  ASSERT_EQ(variant.frames[3].type, ic::Frame_type::predicted);
  EXPECT_EQ(variant.bytes.size(), 1624u);
  EXPECT_EQ(fnv1a(variant.bytes), 0xa619206709406c3eull);
}

TEST(TimeVarying, TheStaticDecoderDecodesIFramesAsDecodeFrameAndRefusesPFrames) {
  const auto seq = isocodec::generate_sequence("merging", 33, 2);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, ic::Encoder_options());
  const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
  ASSERT_EQ(c.frames[1].type, ic::Frame_type::predicted);
  for (int level : {-1, 3}) {
    const ic::Decoded_frame a = ic::decode_static_frame(c.header, c.frames[0], level);
    const ic::Decoded_frame b = ic::decode_frame(c.header, c.frames[0], level);
    EXPECT_EQ(a.mesh.points, b.mesh.points);
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  }
  EXPECT_THROW(ic::decode_static_frame(c.header, c.frames[1]), ic::Invalid_input);
}

TEST(TimeVarying, DecodingFromAnIFrameEqualsTheFullDecode) {
  const auto seq = isocodec::generate_sequence("splitting", 49, 7);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction, 3));
  const auto full = decode_all(s.bytes);
  for (std::size_t first : {std::size_t(3), std::size_t(6)}) {
    ASSERT_EQ(s.frames[first].type, ic::Frame_type::intra) << "--gop 3 forces frame " << first;
    const auto entered = decode_all(s.bytes, first);
    for (std::size_t i = first; i < full.size(); ++i) {
      EXPECT_EQ(entered[i - first].mesh.points, full[i].mesh.points) << "frame " << i;
      EXPECT_EQ(entered[i - first].mesh.triangles, full[i].mesh.triangles) << "frame " << i;
    }
  }
  EXPECT_EQ(s.frames[1].type, ic::Frame_type::predicted);
  // Starting at a P-frame is refused with the frame's index.
  try {
    ic::decode_isosurfaces(s.bytes, -1, 1);
    ADD_FAILURE() << "a decode starting at a P-frame succeeded";
  } catch (const ic::Corrupt_stream& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1"), std::string::npos) << e.what();
  }
  // A progressive decode of a P-frame is the static one of its connectivity.
  const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
  ic::Sequence_decoder d(c.header);
  d.decode(c.frames[0]);
  const ic::Decoded_frame coarse = d.decode(c.frames[1], 3);
  EXPECT_EQ(coarse.mesh.triangles, ic::decode_frame(c.header, c.frames[1], 3).mesh.triangles);
  EXPECT_EQ(d.decode(c.frames[2]).mesh.points, full[2].mesh.points) << "the coarse decode kept the reference";
}

// The connectivity of P-frames in the contexts of the motion-compensated predicted signs
// against the static coding: the same decoded signs every frame, and on moving blobs far fewer
// connectivity bytes (measured at 65^3, 6 frames: 31% fewer on moving, 52% on merging;
// asserted: 20%).
TEST(TimeVarying, PredictedSignContextsShrinkTheConnectivityOfMovingBlobs) {
  for (const std::string name : {"moving", "merging"}) {
    SCOPED_TRACE(name);
    const auto seq = isocodec::generate_sequence(name, 65, 6);
    std::size_t connectivity[2] = {0, 0};
    std::vector<ic::Decoded_frame> decoded[2];
    for (int contexts = 0; contexts < 2; ++contexts) {
      ic::Encoder_options o = mode(ic::Coding_mode::motion_prediction);
      o.predicted_sign_contexts = contexts == 1;
      const ic::Encoded_stream s = ic::encode_isosurfaces(frames_of(seq), seq.inside, o);
      for (const auto& f : s.frames) {
        EXPECT_EQ(f.type, &f == &s.frames[0] ? ic::Frame_type::intra : ic::Frame_type::predicted);
        if (f.type == ic::Frame_type::predicted) connectivity[contexts] += f.connectivity_bytes();
      }
      expect_motion_statistics_as_encoded(s);  // the motion read after either connectivity coding
      decoded[contexts] = decode_all(s.bytes);
    }
    EXPECT_LT(double(connectivity[1]), 0.8 * double(connectivity[0]));
    for (std::size_t i = 0; i < seq.volumes.size(); ++i)
      EXPECT_TRUE(decoded[1][i].connectivity.signs == exact_surface(seq.volumes[i], seq.isovalue, seq.inside).signs &&
                  decoded[0][i].connectivity.signs == decoded[1][i].connectivity.signs)
          << "frame " << i;
  }
}

// The tangential components of predicted vertices coded relative to the motion-compensated
// crossings' mass point against the text's normal-only prediction: the same decoded
// connectivity, the reconstruction error of the tangential components within half their step
// either way, and on a rigidly moving sphere and the advected level set far fewer bytes of
// predicted geometry (measured at 65^3, 5 frames: 39% and 22% fewer; asserted: 15%).
TEST(TimeVarying, TangentialPredictionShrinksThePredictedGeometry) {
  std::vector<ic::Scalar_grid> sphere;
  for (int f = 0; f < 5; ++f) sphere.push_back(sphere_at(65, {{28.1 + 0.7 * f, 30.2 - 0.4 * f, 31.3 + 0.2 * f}}, 14));
  const auto advected = isocodec::generate_sequence("advected", 65, 5);
  const std::vector<std::pair<std::string, std::vector<ic::Volume_frame>>> cases{
      {"sphere", [&] {
         std::vector<ic::Volume_frame> v;
         for (const auto& g : sphere) v.push_back({&g, 0});
         return v;
       }()},
      {"advected", frames_of(advected)}};
  for (const auto& [name, frames] : cases) {
    SCOPED_TRACE(name);
    const ic::Inside inside = name == "sphere" ? ic::Inside::below : advected.inside;
    std::size_t predicted_bytes[2] = {0, 0};
    std::vector<ic::Decoded_frame> decoded[2];
    for (int tangential = 0; tangential < 2; ++tangential) {
      ic::Encoder_options o = mode(ic::Coding_mode::motion_prediction);
      o.tangential_prediction = tangential == 1;
      const ic::Encoded_stream s = ic::encode_isosurfaces(frames, inside, o);
      for (const auto& f : s.frames) {
        EXPECT_EQ(f.type, &f == &s.frames[0] ? ic::Frame_type::intra : ic::Frame_type::predicted);
        if (&f != &s.frames[0]) EXPECT_GT(f.predicted_vertices, f.vertices / 2);
        predicted_bytes[tangential] += f.predicted_geometry_bytes;
      }
      decoded[tangential] = decode_all(s.bytes);
      for (std::size_t i = 0; i < frames.size(); ++i) {
        SCOPED_TRACE("frame " + std::to_string(i));
        const ic::Signed_field field(*frames[i].volume, frames[i].isovalue, inside);
        ASSERT_TRUE(decoded[tangential][i].connectivity.signs == field.sign_grid());
        EXPECT_LE(component_errors(field, decoded[tangential][i]).tangential,
                  0.5 * o.normal_step * o.tangential_factor + 1e-9);
      }
    }
    for (std::size_t i = 0; i < frames.size(); ++i)
      EXPECT_EQ(decoded[0][i].mesh.triangles, decoded[1][i].mesh.triangles) << "frame " << i;
    EXPECT_LT(double(predicted_bytes[1]), 0.85 * double(predicted_bytes[0]));
  }
}

// Levels finer than the block size of a P-frame are coded with the predicted signs: decoding
// them needs the previous frame; coarser ones are decoded without it.
TEST(TimeVarying, ProgressiveDecodingOfPFramesNeedsThePreviousFrameOnlyBelowTheBlockLevel) {
  const auto seq = isocodec::generate_sequence("merging", 49, 3);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction));
  const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
  ASSERT_EQ(c.frames[1].type, ic::Frame_type::predicted);
  const int n = c.header.exponent, first = n - 2;  // 4-voxel unit blocks: octree cells of edge 4
  EXPECT_NO_THROW(ic::decode_frame(c.header, c.frames[1], first));
  EXPECT_THROW(ic::decode_frame(c.header, c.frames[1], first + 1), ic::Corrupt_stream);
  const ic::Sign_grid exact = exact_surface(seq.volumes[1], seq.isovalue, seq.inside).signs;
  for (int level = first + 1; level <= n; ++level) {
    ic::Sequence_decoder d(c.header);
    d.decode(c.frames[0]);
    const ic::Sign_grid& g = d.decode(c.frames[1], level).connectivity.signs;
    const std::uint32_t spacing = 1u << (n - level);
    std::size_t wrong = 0;
    for (std::uint32_t z = 0; z < g.size(); z += spacing)
      for (std::uint32_t y = 0; y < g.size(); y += spacing)
        for (std::uint32_t x = 0; x < g.size(); x += spacing) wrong += g.get(x, y, z) != exact.get(x, y, z);
    EXPECT_EQ(wrong, 0u) << "signs at level " << level;
  }
}

TEST(TimeVarying, AnUnpredictableFrameFallsBackToIntraCodingAtStaticCost) {
  auto seq = isocodec::generate_sequence("merging", 49, 3);
  seq.volumes.push_back(test_volumes::torus(49, 14, 5));  // a new shape elsewhere
  for (float& x : seq.volumes.back().values) x = -x;       // and inside out
  const auto frames = frames_of(seq);
  const auto ff = ic::encode_isosurfaces(frames, seq.inside, mode(ic::Coding_mode::frame_by_frame));
  const auto mp = ic::encode_isosurfaces(frames, seq.inside, mode(ic::Coding_mode::motion_prediction));
  const ic::Frame_statistics& last = mp.frames.back();
  EXPECT_EQ(last.type, ic::Frame_type::intra);
  EXPECT_GT(last.predicted_bytes, last.intra_bytes) << "the encoder tried the P-coding";
  EXPECT_EQ(last.section_bytes(), ff.frames.back().section_bytes());
  // The whole stream: the new shape costs what it costs statically, the frames before it at
  // most that (the P-frames' larger section tables are 12 bytes each).
  EXPECT_LE(mp.bytes.size(), ff.bytes.size() + 12 * (frames.size() - 1));
}

// ---------------------------------------------------------------- decoder look-ups
// The decoder's shortcuts must reproduce the plain computations exactly (the encoder runs the
// same code, so a difference would not show in a round trip, only against older streams).

TEST(DecoderLookups, RoundingEqualsLlround) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(-2000, 2000);
  std::vector<double> xs = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994,
                            -0.49999999999999994, 1e15 + 0.5, -(1e15 + 0.5)};
  for (int i = 0; i < 100000; ++i) {
    const double x = u(random), half = std::round(2 * x) / 2;
    xs.insert(xs.end(), {x, half, std::nextafter(half, 1e9), std::nextafter(half, -1e9)});
  }
  for (double x : xs) ASSERT_EQ(ic::internal::round_to_integer(x), std::llround(x)) << x;
}

TEST(DecoderLookups, BoxVisitsEqualOneCellLookUpsInOrder) {
  std::mt19937 random(3);
  ic::internal::Cell_vertex_table table(5);  // 32 cells per axis: 4 tiles
  std::uint32_t next = 0;
  for (int i = 0; i < 6000; ++i) {
    const std::array<std::uint32_t, 3> o{{std::uint32_t(random() % 32), std::uint32_t(random() % 32), std::uint32_t(random() % 32)}};
    const std::uint32_t count = 1 + random() % 4;
    table.insert(o, next, count);
    next += count;
  }
  for (int i = 0; i < 20000; ++i) {
    const std::array<std::int64_t, 3> o{{std::int64_t(random() % 36) - 2, std::int64_t(random() % 36) - 2,
                                         std::int64_t(random() % 36) - 2}};
    std::vector<std::uint32_t> expected, around, all, box2;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto add = [&](std::uint32_t v) {
            all.push_back(v);
            if (dx || dy || dz) expected.push_back(v);
          };
          table.for_each_vertex({{o[0] + dx, o[1] + dy, o[2] + dz}}, add);
        }
    std::vector<std::uint32_t> expected2;
    for (int c = 0; c < 8; ++c)
      table.for_each_vertex({{o[0] + (c & 1), o[1] + ((c >> 1) & 1), o[2] + (c >> 2)}},
                            [&](std::uint32_t v) { expected2.push_back(v); });
    std::vector<std::uint32_t> with_centre;
    table.for_each_vertex_around<false>(o, [&](std::uint32_t v) { around.push_back(v); });
    table.for_each_vertex_around<true>(o, [&](std::uint32_t v) { with_centre.push_back(v); });
    table.for_each_vertex_in_box<2>(o, [&](std::uint32_t v) { box2.push_back(v); });
    ASSERT_EQ(around, expected) << o[0] << " " << o[1] << " " << o[2];
    ASSERT_EQ(with_centre, all);
    ASSERT_EQ(box2, expected2);
  }
}

TEST(DecoderLookups, BoxFillsEqualPointwiseFills) {
  std::mt19937 random(5);
  for (int exponent : {3, 7}) {
    ic::Sign_grid a(exponent), b(exponent);
    const std::uint32_t n = a.size();
    for (int i = 0; i < 300; ++i) {
      std::array<std::uint32_t, 3> lo, hi;
      for (int k = 0; k < 3; ++k) {
        lo[k] = random() % n;
        hi[k] = lo[k] + random() % (n - lo[k]);
      }
      const bool v = random() % 2;
      a.fill_box(lo, hi, v);
      for (std::uint32_t z = lo[2]; z <= hi[2]; ++z)
        for (std::uint32_t y = lo[1]; y <= hi[1]; ++y)
          for (std::uint32_t x = lo[0]; x <= hi[0]; ++x) b.set(x, y, z, v);
      ASSERT_TRUE(a == b) << "box " << i;
    }
  }
}

TEST(DecoderLookups, GatheredNeighboursEqualTheCellLookUps) {
  const Exact_surface e = exact_surface(sphere_at(40, {{17.3, 19.1, 18.4}}, 11), 0, ic::Inside::below);
  const ic::internal::Vertex_neighbourhoods n(e.signs, e.cells);
  ic::internal::Cell_vertex_table table(e.signs.exponent());
  std::uint32_t next = 0;
  for (ic::Cell_key k : e.cells) {
    const auto o = ic::cell_origin(k);
    const std::uint32_t count = ic::internal::cell_tables().patch_count[ic::cell_configuration(e.signs, o, 1)];
    table.insert(o, next, count);
    next += count;
  }
  auto check = [&](const std::array<std::uint32_t, 3>& o) {
    std::vector<std::uint32_t> got, expected;
    n.for_each_neighbour_vertex(o, [&](std::uint32_t j, unsigned, unsigned) { got.push_back(j); });
    table.for_each_vertex_around<false>({{o[0], o[1], o[2]}}, [&](std::uint32_t j) { expected.push_back(j); });
    EXPECT_EQ(got, expected);
  };
  for (ic::Cell_key k : e.cells) check(ic::cell_origin(k));
  check({{0, 0, 0}});    // cells without vertices: looked up directly
  check({{20, 2, 30}});
}

// The Sequence_decoder hands each frame's cell table to the next frame's reference surface;
// a reference rebuilt from the decoded frame alone predicts the same frames.
TEST(DecoderLookups, SharedReferenceTablesDecodeLikeRebuiltOnes) {
  const auto seq = isocodec::generate_sequence("advected", 49, 4);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction));
  const ic::Stream_contents c = ic::read_stream(s.bytes.data(), s.bytes.size());
  const auto streamed = decode_all(s.bytes);
  ic::Decoded_frame previous = ic::decode_frame(c.header, c.frames[0]);
  for (std::size_t i = 1; i < c.frames.size(); ++i) {
    ASSERT_EQ(c.frames[i].type, ic::Frame_type::predicted);
    const ic::Reference_surface reference(previous.connectivity.signs, previous.connectivity.cells, previous.mesh);
    ic::Decoded_frame d = ic::decode_frame(c.header, c.frames[i], -1, &reference);
    EXPECT_EQ(d.mesh.points, streamed[i].mesh.points) << "frame " << i;
    EXPECT_EQ(d.mesh.triangles, streamed[i].mesh.triangles) << "frame " << i;
    previous = std::move(d);
  }
}

// ---------------------------------------------------------------- bad input

TEST(TimeVarying, FramesOfDifferentGridSizesAreRefused) {
  const auto a = test_volumes::sphere(33, 10), b = test_volumes::sphere(35, 10);
  try {
    ic::encode_isosurfaces({{&a, 0}, {&a, 0}, {&b, 0}}, ic::Inside::below);
    ADD_FAILURE() << "frames of different sizes were encoded";
  } catch (const ic::Invalid_input& e) {
    EXPECT_NE(std::string(e.what()).find("frame 2"), std::string::npos) << e.what();
  }
}

TEST(TimeVarying, CorruptPFramesAreReportedWithTheirIndexAndDecodingResynchronizes) {
  const auto seq = isocodec::generate_sequence("merging", 49, 6);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction, 4));
  const ic::Stream_contents good = ic::read_stream(s.bytes.data(), s.bytes.size());
  ASSERT_EQ(good.frames[2].type, ic::Frame_type::predicted);
  ASSERT_EQ(good.frames[4].type, ic::Frame_type::intra);
  const auto full = decode_all(s.bytes);
  // Each P-frame section made unreadable in turn: empty, or the parameters out of range.
  for (std::size_t section = 2; section < 7; ++section) {
    SCOPED_TRACE("section " + std::to_string(section));
    ic::Stream_contents bad = good;
    if (section == 2) bad.frames[2].sections[2][1] = 0;  // block size 0
    else bad.frames[2].sections[section].clear();
    const auto bytes = ic::write_stream(bad);
    try {
      ic::decode_isosurfaces(bytes);
      ADD_FAILURE() << "the corrupt P-frame decoded";
    } catch (const ic::Corrupt_stream& e) {
      EXPECT_NE(std::string(e.what()).find("frame 2"), std::string::npos) << e.what();
    }
    // A decoder that goes on refuses the P-frame after it and recovers at the I-frame.
    ic::Sequence_decoder d(bad.header);
    d.decode(bad.frames[0]);
    d.decode(bad.frames[1]);
    EXPECT_THROW(d.decode(bad.frames[2]), ic::Corrupt_stream);
    EXPECT_THROW(d.decode(bad.frames[3]), ic::Corrupt_stream);
    EXPECT_EQ(d.decode(bad.frames[4]).mesh.points, full[4].mesh.points);
    EXPECT_EQ(d.decode(bad.frames[5]).mesh.points, full[5].mesh.points);
  }
}

TEST(TimeVarying, StreamsCutMidFrameAreRefused) {
  const auto seq = isocodec::generate_sequence("merging", 49, 3);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction));
  ASSERT_EQ(s.frames.back().type, ic::Frame_type::predicted);
  const std::size_t last_frame = s.frames.back().section_bytes();
  for (std::size_t cut = 1; cut < last_frame; cut += 37) {
    // Cut inside the last (predicted) frame; with and without a checksum that matches.
    std::vector<std::uint8_t> bytes(s.bytes.begin(), s.bytes.end() - std::ptrdiff_t(cut) - 4);
    bytes.resize(bytes.size() + 4);
    EXPECT_THROW(ic::decode_isosurfaces(bytes), ic::Corrupt_stream);
    EXPECT_THROW(ic::decode_isosurfaces(with_checksum(bytes)), ic::Corrupt_stream);
  }
}

TEST(TimeVarying, HostilePFramesNeverCrashTheDecoder) {
  const auto seq = isocodec::generate_sequence("splitting", 49, 3);
  const auto s = ic::encode_isosurfaces(frames_of(seq), seq.inside, mode(ic::Coding_mode::motion_prediction));
  const ic::Stream_contents good = ic::read_stream(s.bytes.data(), s.bytes.size());
  const auto p_frame = std::find_if(s.frames.begin(), s.frames.end(),
                                    [](const ic::Frame_statistics& f) { return f.type == ic::Frame_type::predicted; });
  ASSERT_NE(p_frame, s.frames.end()) << "the splitting blobs are predicted";
  const std::size_t index = std::size_t(p_frame - s.frames.begin());
  std::mt19937 rng(17);
  std::size_t refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    ic::Stream_contents bad = good;
    auto& section = bad.frames[index].sections[std::size_t(trial) % 7];
    if (section.empty()) continue;
    for (int k = 0; k < 3; ++k) section[rng() % section.size()] ^= std::uint8_t(1u << (rng() % 8));
    try {
      const auto meshes = ic::decode_isosurfaces(ic::write_stream(bad));
      for (const auto& p : meshes[index].points)
        for (double x : p) ASSERT_TRUE(std::isfinite(x));
    } catch (const ic::Corrupt_stream&) {
      ++refused;
    }
    try {  // what `isocodec info` reads of the frame: refused or within its counts
      const ic::Motion_statistics m = ic::motion_statistics(bad.header, bad.frames[index]);
      EXPECT_LE(m.affine_leaves, m.motion_leaves);
      EXPECT_LE(m.motion_leaves, m.leaves);
      EXPECT_LE(m.leaves, m.blocks);
      EXPECT_LE(m.predicted_blocks, m.blocks);
    } catch (const ic::Corrupt_stream&) {
    }
  }
  EXPECT_GT(refused, 0u);
}

}  // namespace
