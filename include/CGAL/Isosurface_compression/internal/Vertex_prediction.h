// SPDX-License-Identifier: LGPL-3.0-or-later
// Motion-compensated vertex prediction (the text's section 2.4.3), shared by encoder and
// decoder: both run it on the previous decoded frame, so it must use nothing else.
//
// The previous frame is kept as a Reference_surface (Reference_surface.h): its decoded
// vertices, their normals and a table from grid cells to their vertices. For a
// vertex of patch p in the new crossed cell with lowest corner o, in a block with motion T
// (p + T lies on the previous surface):
// 1. Candidates: the previous vertices of the cells within one cell of the translated cell
//    (origins o + round(T) + {-1,0,1}^3).
// 2. Motion-compensated distance at each corner c: n_v . (c + T - v), v the candidate
//    nearest to c + T (the previous surface's tangent plane there). The prediction is used only
//    where these signs agree with the 8 true corner signs (up to sign_tolerance): elsewhere
//    the surface changed too much locally for the previous frame to help.
// 3. x1 = mean of the linear zero crossings of that distance on the patch's crossed edges,
//    mapped back to the previous frame as x1 + T; x2 = the candidate closest to it in the
//    likelihood ellipsoid of the patch's local frame,
//       ((d.n / r_n)^2 + (d.t1 / r_t)^2 + (d.t2 / r_t)^2 <= 1,  d = x2 - (x1 + T)),
//    and no prediction if there is none, or if n_x2 . n < 1/2 (opposite orientation).
// 4. The tangential components are predicted by x1 (in the new frame): a dual-contouring
//    vertex of a smooth patch sits at its crossings' mass point along the surface (the QEF
//    constrains only the normal direction there), which the motion-compensated crossings
//    predict; the geometry coder codes the tangential residual to it (Geometry_coder.h).
//    The text predicts the normal component only; Prediction_parameters can ask for that.
//    The normal coordinate s is predicted where the frame's normal
//    line through the decoded tangential position b, b + T + s n, meets the previous surface:
//    the hit on the triangles around x2 nearest to the hit on the tangent plane of x2, or, if
//    the line misses them, the plane's hit  s = n_x2 . (x2 - T - b) / (n_x2 . n); clamped to
//    [-1, 1] voxel. The triangle hit h is lifted halfway towards its Phong tessellation,
//       h + 1/2 sum_i lambda_i ((x_i - h) . n_i) n_i   (lambda: barycentric, n_i: normals),
//    since flat triangles lie inside convex parts by about curvature * edge^2 / 8 while the
//    full Phong surface lies outside as much (the tangent plane alone is off by
//    curvature * distance^2 / 2); on a translated sphere of radius 12 voxels the residual
//    RMS is 0.63, 0.56 and 0.63 normal steps (1/32) for a lift of 0, 1/2 and 1.
// In an affine block (a P- or B-frame leaf moving x by T(x) = t + M (x - c)), T is the map's value
// at the cell's centre for the candidates, and each corner c, the mass point x1 and the decoded
// position b move by the map's value there.
// Cost: 27 cell look-ups in a two-level table and O(candidates + one ring) work per vertex.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_VERTEX_PREDICTION_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_VERTEX_PREDICTION_H

#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Reference_surface.h>
#include <CGAL/Isosurface_compression/internal/Contouring.h>
#include <CGAL/Isosurface_compression/internal/Geometry_coder.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// Predicts vertices of the new frame from a reference surface and a block's motion.
class Vertex_predictor {
public:
  /// Corners whose motion-compensated distance is within this many voxels of 0 may disagree
  /// in sign: the distance there is below the prediction's own error. (On the merging
  /// sequence at 65^3 a strict test rejects 21% of the vertices and gains 15%; 0.1 voxel
  /// rejects 1.4% and gains 22%; 0.2 and 0.4 gain no more.)
  static constexpr double sign_tolerance = 0.1;

  Vertex_predictor(const Reference_surface& reference, const Likelihood_ellipsoid& ellipsoid)
      : reference_(reference), ellipsoid_(ellipsoid) {}

  /// The prediction of patch `patch` of the cell at `o` with configuration `config`, in a
  /// block moved by `T`; none where the previous surface does not explain the cell.
  std::optional<Vertex_prediction> predict(const std::array<std::uint32_t, 3>& o, unsigned config,
                                         unsigned patch, const Vec3& T, const Affine_motion* affine = nullptr) {
    // The motion at x: T, or an affine block's map (T is its value at the cell's centre).
    auto motion_at = [&](const Vec3& x) { return affine ? affine->at(x) : T; };
    const auto& P = reference_.surface().points;
    const auto& N = reference_.normals();
    std::size_t count = 0;  // at most 4 vertices in each of the 27 cells
    const std::array<std::int64_t, 3> shift{
        {round_to_integer(T[0]), round_to_integer(T[1]), round_to_integer(T[2])}};
    reference_.table().for_each_vertex_around<true>({{o[0] + shift[0], o[1] + shift[1], o[2] + shift[2]}},
                                                    [&](std::uint32_t v) {
                                                      candidates_[count] = v;
                                                      points_[count++] = P[v];
                                                    });
    if (count == 0) return std::nullopt;
    std::array<double, 8> distance;
    for (unsigned c = 0; c < 8; ++c) {
      const Vec3 corner{{double(o[0] + (c & 1)), double(o[1] + ((c >> 1) & 1)), double(o[2] + ((c >> 2) & 1))}};
      const Vec3 Tc = motion_at(corner);
      const Vec3 y{{corner[0] + Tc[0], corner[1] + Tc[1], corner[2] + Tc[2]}};
      std::size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < count; ++j) {
        const double d = squared_distance(y, points_[j]);
        if (d < best) std::tie(best, nearest) = std::make_pair(d, j);
      }
      distance[c] = dot(N[candidates_[nearest]], minus(y, points_[nearest]));
      const bool inside = (config >> c) & 1u;
      if (inside != (distance[c] < 0) && std::abs(distance[c]) > sign_tolerance) return std::nullopt;
    }
    const Cell_tables& t = cell_tables();
    Vec3 x0{{0, 0, 0}};  // the crossings' mass point in the new frame
    int crossings = 0;
    for (unsigned e = 0; e < 12; ++e) {
      if (t.patch_of_edge[config][e] != int(patch)) continue;
      const auto ends = edge_corners(e);
      const double da = distance[ends[0]], db = distance[ends[1]];
      const double s = da == db ? 0.5 : std::clamp(da / (da - db), 0.0, 1.0);
      for (int k = 0; k < 3; ++k) {
        const double a = o[k] + ((ends[0] >> k) & 1u), b = o[k] + ((ends[1] >> k) & 1u);
        x0[k] += a + s * (b - a);
      }
      ++crossings;
    }
    for (double& x : x0) x /= crossings;
    const Vec3 T0 = motion_at(x0);
    const Vec3 x1{{x0[0] + T0[0], x0[1] + T0[1], x0[2] + T0[2]}};  // mapped to the previous frame
    const Patch_frame& f = t.frames[config][patch];
    std::optional<std::uint32_t> x2;
    double best = 1;
    for (std::size_t j = 0; j < count; ++j) {
      const Vec3 d = minus(points_[j], x1);
      const double a = dot(d, f.normal) / ellipsoid_.normal_radius;
      const double b = dot(d, f.tangent1) / ellipsoid_.tangential_radius;
      const double c = dot(d, f.tangent2) / ellipsoid_.tangential_radius;
      const double m = a * a + b * b + c * c;
      if (m <= best) std::tie(best, x2) = std::make_pair(m, std::optional<std::uint32_t>(candidates_[j]));
    }
    if (!x2 || dot(N[*x2], f.normal) < 0.5) return std::nullopt;
    Vertex_prediction out{*x2, T, x0};
    if (affine) out.affine = *affine;
    return out;
  }

  /// The predicted normal coordinate s of a vertex at b + s n (b: the decoded tangential
  /// position, n: the frame normal).
  double normal_coordinate(const Vertex_prediction& p, const Vec3& b, const Vec3& n) const {
    const auto& P = reference_.surface().points;
    const Vec3& x2 = P[p.previous_vertex];
    const Vec3& n2 = reference_.normals()[p.previous_vertex];
    const Vec3 Tb = p.affine ? p.affine->at(b) : p.motion;
    const Vec3 origin{{b[0] + Tb[0], b[1] + Tb[1], b[2] + Tb[2]}};
    double plane = dot(n2, minus(x2, origin)) / dot(n2, n);
    // A reference vertex without a normal (n2 = 0 where its quads' normals cancel) gives 0 / 0:
    // the plane through it is unknown, take the vertex's tangent position (0). (NaN went on to
    // a NaN vertex that the decoder refuses; finite and infinite values are left as they were,
    // so every stream that decoded before decodes the same.)
    if (std::isnan(plane)) plane = 0;
    double best = plane, margin = std::numeric_limits<double>::infinity();
    reference_.for_each_incident_triangle(p.previous_vertex, [&](const std::array<std::uint32_t, 3>& t) {
      // The line origin + s n against triangle t (Moller-Trumbore, barycentric test).
      const Vec3 e1 = minus(P[t[1]], P[t[0]]), e2 = minus(P[t[2]], P[t[0]]);
      const Vec3 h = cross(n, e2);
      const double det = dot(e1, h);
      if (std::abs(det) < 1e-12) return;
      const Vec3 w = minus(origin, P[t[0]]);
      const double u = dot(w, h) / det;
      const Vec3 q = cross(w, e1);
      const double v = dot(n, q) / det;
      if (u < 0 || v < 0 || u + v > 1) return;
      double s = dot(e2, q) / det;
      // Phong tessellation: the hit moved to the blend of its projections onto the
      // vertices' tangent planes, which follows the surface's curvature.
      const Vec3 hit{{origin[0] + s * n[0], origin[1] + s * n[1], origin[2] + s * n[2]}};
      const double lambda[3] = {1 - u - v, u, v};
      double lift = 0;
      for (int i = 0; i < 3; ++i) {
        const Vec3& ni = reference_.normals()[t[i]];
        lift -= lambda[i] * dot(minus(hit, P[t[i]]), ni) * dot(ni, n);
      }
      s += 0.5 * lift;
      if (std::abs(s - plane) < margin) std::tie(margin, best) = std::make_pair(std::abs(s - plane), s);
    });
    return std::clamp(best, -1.0, 1.0);
  }

private:
  const Reference_surface& reference_;
  Likelihood_ellipsoid ellipsoid_;
  // The candidates of the current query and their positions: at most 4 vertices per cell.
  std::array<std::uint32_t, 27 * 4> candidates_;
  std::array<Vec3, 27 * 4> points_;
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
