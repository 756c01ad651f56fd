// SPDX-License-Identifier: LGPL-3.0-or-later
// Geometry coding: each dual-contouring vertex as a residual in the local frame of its patch.
//
// For a vertex x of patch p in the grid cell with lowest corner o and sign configuration c,
// the frame gives a predicted position o + f.origin (the table origin of internal/
// Cell_tables.h), a normal axis f.normal (the table normal averaged over the neighbouring
// cells, vertex_normals()) and tangent axes f.tangent1, f.tangent2. The residual
// r = x - (o + f.origin) is quantized as
//   q_t = round(r . tangent_i / tangential_step),  b = o + f.origin + sum q_t tangential_step tangent_i,
//   q_n = round(t* / normal_step),  t* = r . normal + clamp(e . m / (normal . m), +- ts / 8),
// with normal_step <= tangential_step (the normal component carries the shape), and
// reconstructed as b + q_n normal_step normal. t* is closed-loop (encoder only: the decoder
// just reconstructs): e = x - b - (r . normal) normal is the tangential quantization error
// and m the exact surface's normal at x (surface_normals()), so the decoder's line b + t normal
// meets the exact surface's tangent plane at t*, and the tangential error slides the vertex
// along the surface instead of off it (closed_loop_normal_coordinate(); the open-loop
// r . normal where normal . m < 1/2). Not clamped to the cell: each tangential component of
// the reconstruction error is at most half its step, the normal one at most half a normal
// step plus ts / 8 (ts the tangential step), so a vertex leaves its cell by at most that
// much. The q are coded with code_integer(), the
// tangential ones first, each in its own context set per configuration c, then the normal one
// in a context set chosen by the plane of the decoded neighbours (normal_context()).
// Predicted vertices (P-frames, Vertex_prediction.h) code the tangential components relative
// to the predicted position x1 (when the prediction has one; the text's method has not),
//   q_t = round((r - d) . tangent_i / tangential_step),  d = x1 - (o + f.origin),
//   b = o + f.origin + sum (d . tangent_i + q_t tangential_step) tangent_i,
// in one context set per component of their own (stream version 7; version 6 coded them in
// the per-configuration sets of the static residuals, whose statistics they blurred: at step
// 1/32 the own sets code the deforming metaballs at 8 voxels per frame in 1.3 % fewer bytes
// (the unpredicted residuals 3.5 % fewer, the predicted ones 1.3 %) and the Enright frames
// in 0.3 % fewer; own sets per configuration gained 1.0 %, the same sets split by the
// prediction's likelihood-ellipsoid distance 1.3 %, both more contexts to learn; on the noisy
// HeadMRVolume isovalue sweep they cost 0.39 %, on the 4-D MRI series 0.01-0.07 %), and with s
// the predicted normal coordinate at b
//   q_n = round((t* - s) / normal_step),  x = b + (s + level(q_n) normal_step) normal,
// level() the Lloyd reconstruction of Lloyd_quantizer.h (error < 1 normal step), in their own
// context sets chosen by the decoded neighbours' plane relative to s; the predicted vertices' residuals go to their own stream.
// Triangulation: each quad of the exact surface is split along its shorter diagonal. The
// decoder guesses the same rule on the decoded positions; where the guess differs (nearly
// equal diagonals), a flip bit corrects it, so the decoded mesh has exactly the encoder's
// triangles. Flip bits are coded in 12 contexts of the guess's margin
// |d02^2 - d13^2| / (d02^2 + d13^2) (log2 buckets); they cost about 0.3 bit per vertex at
// the default steps, less at finer ones. This needs the decoder to reproduce the encoder's reconstructed doubles exactly,
// which IEEE-754 arithmetic does (no -ffast-math, no differing FMA contraction).
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_GEOMETRY_CODER_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_GEOMETRY_CODER_H

#include <CGAL/Isosurface_compression/Errors.h>
#include <CGAL/Isosurface_compression/internal/Binary_arithmetic_coder.h>
#include <CGAL/Isosurface_compression/internal/Contouring.h>
#include <CGAL/Isosurface_compression/internal/Lloyd_quantizer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// Quantization steps in lattice units (1 = one voxel). The tangential step is 4 normal steps
/// by default (Encoder_options::tangential_factor, chosen by the benchmark: see the manual).
struct Quantization {
  double normal_step = 1.0 / 32;
  double tangential_step = 1.0 / 8;
};

/// An affine block motion: the point x moves by translation + matrix (x - centre) (matrix row
/// by row).
struct Affine_motion {
  Vec3 translation;
  std::array<double, 9> matrix;
  Vec3 centre;
  Vec3 at(const Vec3& x) const {
    const Vec3 d{{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]}};
    Vec3 out = translation;
    for (int r = 0; r < 3; ++r) out[r] += matrix[3 * r] * d[0] + matrix[3 * r + 1] * d[1] + matrix[3 * r + 2] * d[2];
    return out;
  }
};

/// The prediction from the next reference in a bidirectional block: its x2, T and affine map.
struct Next_reference_match {
  std::uint32_t previous_vertex;
  Vec3 motion;
  std::optional<Affine_motion> affine;
};

/// A vertex prediction (a P- or B-frame's, Vertex_prediction.h): the previous vertex x2 it
/// rests on, the block's motion T and the predicted position x1 in the new frame, whose
/// tangential components the residuals are relative to (none: the tangential components are
/// coded statically, as in the text). `reference`: the reference surface of x2 (a B-frame's
/// 0 = previous, 1 = next); `next`: in a bidirectional block, x2, T and the affine map of the
/// prediction from the next reference, averaged with this one (internal/Predicted_coding.h).
struct Vertex_prediction {
  std::uint32_t previous_vertex;
  Vec3 motion;
  std::optional<Vec3> position;
  unsigned reference = 0;
  std::optional<Next_reference_match> next;
  /// An affine block's motion (`motion` is then its value at the cell's centre).
  std::optional<Affine_motion> affine;
};

/// The predictor of static coding: no vertex is predicted.
struct No_prediction {
  std::optional<Vertex_prediction> operator()(const std::array<std::uint32_t, 3>&, unsigned, unsigned) const {
    return std::nullopt;
  }
  double normal_coordinate(const Vertex_prediction&, const Vec3&, const Vec3&) const { return 0; }
};

/// The vertices of the crossed grid cells by cell (their Cell_vertices: constant-time
/// lookups, each vertex's configuration and patch) and, gathered once in look-up order, the
/// vertices of the 26 cells around each listed cell, which the frame normals and the normal
/// contexts both visit. Built once per frame: the encoder's codings of a frame and the
/// decoder's contouring share it.
class Vertex_neighbourhoods {
public:
  /// `index`: the Cell_vertices of the unit cells `cells`.
  Vertex_neighbourhoods(Cell_vertices index, const std::vector<Cell_key>& cells) : index_(std::move(index)) {
    const Cell_vertex_table& table = index_.table();
    range_.resize(index_.vertex_count());
    neighbours_.reserve(16 * cells.size());
    std::uint32_t v = 0;
    for (Cell_key k : cells) {
      const auto o = cell_origin(k);
      const std::uint32_t begin = std::uint32_t(neighbours_.size());
      table.for_each_vertex_around<false>({{o[0], o[1], o[2]}}, [&](std::uint32_t j) { neighbours_.push_back(j); });
      const std::uint32_t end = std::uint32_t(neighbours_.size());
      for (std::uint32_t e = table.entry({{o[0], o[1], o[2]}}) & 7u; e > 0; --e) range_[v++] = {{begin, end}};
    }
  }
  Vertex_neighbourhoods(const Sign_grid& g, const std::vector<Cell_key>& cells)
      : Vertex_neighbourhoods(Cell_vertices(g, cells), cells) {}
  std::size_t vertex_count() const { return index_.vertex_count(); }
  const Cell_vertices& index() const { return index_; }
  /// Hands the Cell_vertices on (a decoder keeps them for the next frame's reference).
  Cell_vertices take_index() { return std::move(index_); }
  /// Calls visit(j, config, patch) for every vertex j of the 26 cells around the cell at o.
  template <class Visit>
  void for_each_neighbour_vertex(const std::array<std::uint32_t, 3>& o, Visit&& visit) const {
    const Cell_vertex_table& table = index_.table();
    const std::uint32_t e = table.entry({{o[0], o[1], o[2]}});
    auto visit_vertex = [&](std::uint32_t j) { visit(j, index_.configuration_of_vertex(j), index_.patch_of_vertex(j)); };
    if (e == 0) {  // not a listed cell
      table.for_each_vertex_around<false>({{o[0], o[1], o[2]}}, visit_vertex);
      return;
    }
    const std::array<std::uint32_t, 2>& r = range_[e >> 3];
    for (std::uint32_t i = r[0]; i < r[1]; ++i) visit_vertex(neighbours_[i]);
  }

private:
  Cell_vertices index_;
  std::vector<std::uint32_t> neighbours_;               // per listed cell, its neighbours' vertices
  std::vector<std::array<std::uint32_t, 2>> range_;     // per vertex, its cell's range of neighbours_
};

/// Patches of neighbouring cells whose normals make less than about 73 degrees are taken to
/// be the same sheet of the surface.
constexpr double same_sheet_cosine = 0.3;

/// The frame normal of every vertex (for_each_cell_vertex order), from the signs alone:
///   n = normalize(n0 + sum of the table normals m of the neighbouring cells' patches with m . n0 > 0.3),
/// n0 the table normal of the vertex's patch, over the 26 neighbouring cells. A table normal
/// is one of a few directions (median 17 degrees from the true normal of a sphere, 90th
/// percentile 30); the average is within 4 (9) degrees, so that tangential quantization error
/// moves the vertex mostly along the surface.
inline std::vector<Vec3> vertex_normals(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                        const Vertex_neighbourhoods& neighbourhoods) {
  const Cell_tables& t = cell_tables();
  std::vector<Vec3> normals;
  normals.reserve(neighbourhoods.vertex_count());
  for_each_cell_vertex(g, cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>& o, unsigned config,
                                        unsigned patch) {
    const Vec3& own = t.frames[config][patch].normal;
    Vec3 sum = own;
    neighbourhoods.for_each_neighbour_vertex(o, [&](std::uint32_t, unsigned c, unsigned p) {
      const Vec3& m = t.frames[c][p].normal;
      if (dot(m, own) > same_sheet_cosine)
        for (int k = 0; k < 3; ++k) sum[k] += m[k];
    });
    const double length = std::sqrt(dot(sum, sum));  // >= 1: every term has a positive own component
    normals.push_back({{sum[0] / length, sum[1] / length, sum[2] / length}});
  });
  return normals;
}

/// The local frame of a vertex of patch `patch` in a cell of configuration `config`: the
/// table origin, the vertex normal and tangents from it.
inline Patch_frame vertex_frame(unsigned config, unsigned patch, const Vec3& normal) {
  Patch_frame f;
  f.origin = cell_tables().frames[config][patch].origin;
  f.normal = normal;
  set_tangents(f);
  return f;
}

/// Number of contexts of a normal residual (see normal_context()).
constexpr unsigned normal_contexts = 14;

/// Context of the normal residual of vertex i with decoded tangential position b: over its
/// decoded neighbours j < i on the same sheet, the offset of their plane along the normal
/// from the coordinate the residual is relative to (0, or a P-frame's prediction s0),
/// s = mean (p_j - b) . n - s0, bucketed as the signed floor(log2(1 + |s| / normal_step))
/// clamped to 6 (13 contexts); 0 when no neighbour is decoded yet. The residual itself is not
/// shifted by s: where neighbours predict badly (noisy scans) the adaptive models of that
/// bucket learn it instead of paying for a wrong shift.
inline unsigned normal_context(const Vertex_neighbourhoods& neighbourhoods, const std::array<std::uint32_t, 3>& o,
                               std::size_t i, const std::vector<Vec3>& normals,
                               const std::vector<Vec3>& positions, const Vec3& b, double normal_step,
                               double s0) {
  const Vec3& n = normals[i];
  double sum = 0;
  unsigned count = 0;
  neighbourhoods.for_each_neighbour_vertex(o, [&](std::uint32_t j, unsigned, unsigned) {
    if (j >= i || dot(normals[j], n) <= same_sheet_cosine) return;
    sum += dot(minus(positions[j], b), n);
    ++count;
  });
  if (count == 0) return 0;
  const double s = sum / count - s0, a = std::abs(s) / normal_step;
  int k = 0;
  while (k < 6 && a + 1 >= double(2 << k)) ++k;
  return unsigned(7 + (s < 0 ? -k : k));
}

/// The exact surface's unit normal at each of its vertices (`positions`: the exact
/// dual-contouring vertices, for_each_cell_vertex order): the sum of the vector areas
/// (p2 - p0) x (p3 - p1) / 2 of the quads around the vertex, normalized (zero where the sum
/// vanishes). Either split of a quad has that vector area, so the exact diagonals are not
/// needed. Encoder only: the decoder does not know the exact surface.
inline std::vector<Vec3> surface_normals(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                         const std::vector<Vec3>& positions) {
  std::vector<Vec3> sum(positions.size(), Vec3{{0, 0, 0}});
  contour_cells(g, cells, 1, positions, [&](const std::vector<Vec3>& P, const std::array<std::uint32_t, 4>& q) {
    const Vec3 area = cross(minus(P[q[2]], P[q[0]]), minus(P[q[3]], P[q[1]]));
    for (std::uint32_t v : q)
      for (int k = 0; k < 3; ++k) sum[v][k] += area[k];
    return true;
  });
  for (Vec3& m : sum) {
    const double length = std::sqrt(dot(m, m));
    if (length > 0)
      for (double& c : m) c /= length;
  }
  return sum;
}

/// Largest closed-loop correction of a normal coordinate, in tangential steps (see
/// closed_loop_normal_coordinate()): half a normal step at the default tangential factor 4.
/// The correction a vertex needs is about tan(angle between n and m) times its tangential
/// error (at most ts / sqrt(2)); 1/8 ts keeps most of the smooth shapes' gain, while 1/4
/// and 1/2 let the noisy scans' rough normals push vertices off the surface (measured: 1-4 %
/// and 3-7 % more bytes there at Draco's 10-bit Hausdorff distance, see the manual).
constexpr double max_closed_loop_correction = 0.125;

/// The normal coordinate an encoder quantizes (closed loop): with b the decoded tangential
/// position of the vertex x (so x - b = r . n n + the tangential error e), the coordinate t
/// at which the decoder's line b + t n meets the exact surface's tangent plane at x (unit
/// normal m):
///   t* = (x - b) . m / (n . m) = r . n + e . m / (n . m),
/// clamped to r . n +- max_closed_loop_correction * tangential_step; the open-loop r . n
/// where that plane is within 60 degrees of the line (|n . m| < 1/2, m zero included). The
/// tangential error then slides the decoded vertex along the surface instead of off it.
inline double closed_loop_normal_coordinate(const Vec3& x, const Vec3& b, const Vec3& n, const Vec3& m,
                                            double open_loop, double tangential_step) {
  const double nm = dot(n, m);
  if (!(std::abs(nm) >= 0.5)) return open_loop;
  const double limit = max_closed_loop_correction * tangential_step;
  return open_loop + std::clamp(dot(minus(x, b), m) / nm - open_loop, -limit, limit);
}

/// Context sets of the residual components.
struct Geometry_models {
  std::vector<Integer_models> normal = std::vector<Integer_models>(normal_contexts);
  std::vector<Integer_models> tangential = std::vector<Integer_models>(512);  // [config][component]
  std::vector<Integer_models> predicted_normal = std::vector<Integer_models>(normal_contexts);
  std::array<Integer_models, 2> predicted_tangential;  // [component]
};

/// Shared by encoder and decoder: on return `positions` (one per vertex, for_each_cell_vertex
/// order) holds the decoded positions. The encoder passes the exact ones in. `predict(o,
/// config, patch)` gives the vertex's prediction or none, and predict.normal_coordinate(
/// prediction, b, normal) its normal coordinate at the decoded tangential position b
/// (Vertex_predictor's interface); predicted vertices go to
/// `predicted`, the others to `unpredicted` (the same coder in static coding). The residuals
/// of predicted normal components, in steps, are appended to `predicted_residuals` if given.
/// An encoder passes the exact surface's normals (surface_normals()) as `closed_loop`: the
/// normal coordinates are then closed-loop (closed_loop_normal_coordinate()); a decoder, or an
/// encoder without them (open loop: the normal coordinate r . n), passes null.
template <class Coder, class Predict>
void code_geometry(Coder& unpredicted, Coder& predicted, const Sign_grid& g,
                   const std::vector<Cell_key>& cells, const Vertex_neighbourhoods& neighbourhoods,
                   const Quantization& q, const Lloyd_quantizer& lloyd, Predict&& predict,
                   std::vector<Vec3>& positions, std::vector<double>* predicted_residuals = nullptr,
                   const std::vector<Vec3>* closed_loop = nullptr) {
  const std::vector<Vec3> normals = vertex_normals(g, cells, neighbourhoods);
  Geometry_models models;
  std::size_t i = 0;
  for_each_cell_vertex(g, cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>& o,
                                        unsigned config, unsigned patch) {
    const Patch_frame f = vertex_frame(config, patch, normals[i]);
    const Vec3 base{{o[0] + f.origin[0], o[1] + f.origin[1], o[2] + f.origin[2]}};
    Vec3& x = positions[i];
    const Vec3 r{{x[0] - base[0], x[1] - base[1], x[2] - base[2]}};
    const std::optional<Vertex_prediction> prediction = predict(o, config, patch);
    Coder& coder = prediction ? predicted : unpredicted;
    // The tangential offsets the residuals are relative to.
    double d1 = 0, d2 = 0;
    if (prediction && prediction->position) {
      const Vec3 d = minus(*prediction->position, base);
      d1 = dot(d, f.tangent1);
      d2 = dot(d, f.tangent2);
    }
    Integer_models& m1 = prediction ? models.predicted_tangential[0] : models.tangential[2 * config];
    Integer_models& m2 = prediction ? models.predicted_tangential[1] : models.tangential[2 * config + 1];
    const std::int32_t q1 = code_integer(coder, std::int32_t(std::lround((dot(r, f.tangent1) - d1) / q.tangential_step)), m1);
    const std::int32_t q2 = code_integer(coder, std::int32_t(std::lround((dot(r, f.tangent2) - d2) / q.tangential_step)), m2);
    Vec3 b;
    for (int k = 0; k < 3; ++k)
      b[k] = base[k] + (d1 + q1 * q.tangential_step) * f.tangent1[k] + (d2 + q2 * q.tangential_step) * f.tangent2[k];
    // The coordinate to quantize along the normal (the encoder's; a decoder ignores it).
    double target = dot(r, f.normal);
    if (closed_loop) target = closed_loop_normal_coordinate(x, b, f.normal, (*closed_loop)[i], target, q.tangential_step);
    double normal_coordinate;
    if (prediction) {
      const double s = predict.normal_coordinate(*prediction, b, f.normal);
      const double e = (target - s) / q.normal_step;
      if (predicted_residuals) predicted_residuals->push_back(e);
      const std::int32_t qn =
          code_integer(coder, std::int32_t(Lloyd_quantizer::index(e)),
                       models.predicted_normal[normal_context(neighbourhoods, o, i, normals, positions, b, q.normal_step, s)]);
      normal_coordinate = s + lloyd.reconstruct(qn) * q.normal_step;
    } else {
      const unsigned context = normal_context(neighbourhoods, o, i, normals, positions, b, q.normal_step, 0);
      const std::int32_t qn =
          code_integer(coder, std::int32_t(std::lround(target / q.normal_step)), models.normal[context]);
      normal_coordinate = qn * q.normal_step;
    }
    for (int k = 0; k < 3; ++k) x[k] = b[k] + normal_coordinate * f.normal[k];
    ++i;
  });
}

/// Chooses quad diagonals during contouring; codes (encoder) or applies (decoder) the flips
/// of the shorter-diagonal guess. `exact` holds the encoder's choices, null in a decoder.
template <class Coder>
struct Diagonal_split {
  Coder& coder;
  const std::vector<bool>* exact = nullptr;
  std::size_t next = 0;
  std::array<Adaptive_bit_model, 12> models{};

  bool operator()(const std::vector<Vec3>& P, const std::array<std::uint32_t, 4>& q) {
    const double a = squared_distance(P[q[0]], P[q[2]]), b = squared_distance(P[q[1]], P[q[3]]);
    const bool guess = a <= b;
    const double margin = std::abs(a - b) / (a + b + 1e-300);
    const unsigned ctx = margin > 0 ? unsigned(std::min(11.0, std::floor(-std::log2(margin)))) : 11;
    if (exact && next >= exact->size()) throw Invalid_input("diagonal choices do not match the quads");
    const bool flip = coder.code(exact && (*exact)[next] != guess, models[ctx]);
    ++next;
    return guess != flip;
  }
};

/// An encoder's vertex lies in its cell up to its reconstruction error (half a tangential
/// step per tangent axis; along the normal half a normal step, a full one for predicted
/// vertices, plus the closed-loop correction of at most max_closed_loop_correction
/// tangential steps): anything farther outside the grid box comes from corrupted residuals.
inline void check_inside_grid(const std::vector<Vec3>& positions, const Sign_grid& g, const Quantization& q) {
  const double normal = q.normal_step + max_closed_loop_correction * q.tangential_step;
  const double slack = std::sqrt(normal * normal + 0.5 * q.tangential_step * q.tangential_step);
  const double high = double(g.size() - 1) + slack;
  for (const auto& p : positions)
    for (double x : p)
      if (!(x >= -slack && x <= high))
        throw Corrupt_stream("a decoded vertex lies outside the grid (corrupted geometry)");
}

/// The diagonal choices of the exact surface, in quad order.
inline std::vector<bool> exact_diagonals(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                         const std::vector<std::array<double, 3>>& exact) {
  std::vector<bool> choices;
  contour_cells(g, cells, 1, exact,
                          [&](const std::vector<Vec3>& P, const std::array<std::uint32_t, 4>& q) {
                            choices.push_back(shorter_diagonal_02(P, q));
                            return choices.back();
                          });
  return choices;
}

/// Codes the flips that turn the decoder's diagonal guesses on `decoded` into `exact`.
inline std::vector<std::uint8_t> encode_diagonals(const Sign_grid& g,
                                                  const std::vector<Cell_key>& cells,
                                                  const std::vector<std::array<double, 3>>& decoded,
                                                  const std::vector<bool>& exact) {
  Bit_encoder coder;
  Diagonal_split<Bit_encoder> split{coder, &exact};
  contour_cells(g, cells, 1, decoded, split);
  return coder.coder.finish();
}

/// encode_geometry() with the frame's neighbourhoods built by the caller.
inline std::vector<std::uint8_t> encode_geometry(const Sign_grid& g, const std::vector<Cell_key>& cells,
                                                 const Vertex_neighbourhoods& neighbourhoods, const Quantization& q,
                                                 const std::vector<Vec3>& exact_normals, std::vector<Vec3>& positions) {
  Bit_encoder coder;
  code_geometry(coder, coder, g, cells, neighbourhoods, q, Lloyd_quantizer(), No_prediction(), positions, nullptr,
                &exact_normals);
  return coder.coder.finish();
}

/// decode_geometry() with the frame's neighbourhoods built by the caller.
inline std::vector<Vec3> decode_geometry(const std::vector<std::uint8_t>& bytes, const Sign_grid& g,
                                         const std::vector<Cell_key>& cells,
                                         const Vertex_neighbourhoods& neighbourhoods, const Quantization& q) {
  std::vector<Vec3> positions(neighbourhoods.vertex_count(), {{0, 0, 0}});
  Bit_decoder coder{Range_decoder(bytes.data(), bytes.size())};
  code_geometry(coder, coder, g, cells, neighbourhoods, q, Lloyd_quantizer(), No_prediction(), positions);
  check_inside_grid(positions, g, q);
  return positions;
}

/// Codes the vertices of the crossed grid cells `cells` (stream order), closed-loop with the
/// exact surface's normals `exact_normals` (surface_normals() of the exact
/// positions); `positions`, the exact ones, are replaced by what the decoder will reconstruct.
inline std::vector<std::uint8_t> encode_geometry(const Sign_grid& g,
                                                 const std::vector<Cell_key>& cells,
                                                 const Quantization& q,
                                                 const std::vector<std::array<double, 3>>& exact_normals,
                                                 std::vector<std::array<double, 3>>& positions) {
  return encode_geometry(g, cells, Vertex_neighbourhoods(g, cells), q, exact_normals, positions);
}

/// Decodes the vertices of the crossed grid cells `cells` (stream order).
inline std::vector<std::array<double, 3>> decode_geometry(const std::vector<std::uint8_t>& bytes,
                                                          const Sign_grid& g,
                                                          const std::vector<Cell_key>& cells,
                                                          const Quantization& q) {
  return decode_geometry(bytes, g, cells, Vertex_neighbourhoods(g, cells), q);
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
