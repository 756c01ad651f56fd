// SPDX-License-Identifier: LGPL-3.0-or-later
// Reproducible time-varying volumes with topology changes, for the isocodec demo, the tests
// and the benchmark (no external data, no randomness: a sequence is a function of its name,
// grid size and frame count).
//
// Coordinates are normalized to the unit cube, x = i / (n - 1), so a sequence looks the same at
// every grid size. Each sequence is defined by 20 frames (as the text's fluid sequences), at
// times t_f = f / 19; fewer frames give its beginning, more frames continue the motion. Metaball sequences: the smooth union of the balls' signed distances,
//   phi = -k log sum_i exp(-(|x - c_i(t)| - r_i) / k),  k = 0.02,
// in voxels, isovalue 0, inside below: blobs that fuse through a smooth neck and separate
// again, with a distance-like field as a fluid simulation's level set has (the classic
// sum r_i^2 / |x - c_i|^2 field bends so much within a voxel that linear interpolation of
// edge crossings misplaces vertices by up to a tenth of a voxel, differently in every frame).
// "moving": three balls on circles of different radii and speeds (merging and splitting as
// they pass each other), "merging": two balls approaching until they fuse, "splitting": the
// reverse with a third ball budding off. "advected": Enright's
// deformation test (a sphere of radius 0.15 at (0.35, 0.35, 0.35) in the velocity field
//   u = 2 sin^2(pi x) sin(2 pi y) sin(2 pi z),  v = -sin(2 pi x) sin^2(pi y) sin(2 pi z),
//   w = -sin(2 pi x) sin(2 pi y) sin^2(pi z),
// times cos(pi t / 3)), at t = 0.3 t_f: phi(x, t) = |X_t(x) - c| - r, X_t the backward
// flow map, advanced frame to frame by one RK4 step per voxel and trilinear interpolation of
// the previous map (semi-Lagrangian on the smooth map, so the level set stays sharp); phi in
// voxels, inside below 0.
// "deforming-2", "deforming-4", "deforming-8": four balls on tilted circular orbits around the
// centre, in both directions, whose centres move 2, 4 or 8 voxels per frame (of a 129^3 grid;
// the same fraction of the cube at other sizes), the frame count free: the same smooth union
// with k = 0.06 (8 voxels at 129^3), so the fields add up over long range and the shapes bulge
// towards each other, merge and split as the balls pass (one translation per block does not
// describe that; the blobs sequences above barely deform).
#ifndef ISOCODEC_GENERATED_SEQUENCES_H
#define ISOCODEC_GENERATED_SEQUENCES_H

#include <CGAL/Isosurface_compression/Sign_grid.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace isocodec {

namespace ic = CGAL::Isosurface_compression;

struct Generated_sequence {
  std::string name;
  std::vector<ic::Scalar_grid> volumes;
  double isovalue = 0;
  ic::Inside inside = ic::Inside::above;
};

inline const std::vector<std::string>& generated_sequence_names() {
  static const std::vector<std::string> names = {"moving",      "merging",     "splitting", "advected",
                                                  "deforming-2", "deforming-4", "deforming-8"};
  return names;
}

namespace internal {

using Point = std::array<double, 3>;

template <class F>
ic::Scalar_grid sample_unit_cube(std::size_t n, F&& f) {
  ic::Scalar_grid g;
  g.dims = {{n, n, n}};
  g.values.resize(n * n * n);
  const double s = 1.0 / double(n - 1);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        g.values[i + n * (j + n * k)] = float(f(Point{{double(i) * s, double(j) * s, double(k) * s}}));
  return g;
}

struct Ball {
  Point centre;
  double radius;
};

inline ic::Scalar_grid metaballs(std::size_t n, const std::vector<Ball>& balls, double k = 0.02) {
  const double voxels = double(n - 1);
  return sample_unit_cube(n, [&](const Point& x) {
    std::vector<double> d;
    for (const Ball& b : balls)
      d.push_back(std::sqrt((x[0] - b.centre[0]) * (x[0] - b.centre[0]) +
                            (x[1] - b.centre[1]) * (x[1] - b.centre[1]) +
                            (x[2] - b.centre[2]) * (x[2] - b.centre[2])) - b.radius);
    const double nearest = *std::min_element(d.begin(), d.end());
    double sum = 0;
    for (double di : d) sum += std::exp(-(di - nearest) / k);
    return (nearest - k * std::log(sum)) * voxels;
  });
}

// The balls at time t (0 .. 1 over the sequence's 20 frames).
inline std::vector<Ball> balls_at(const std::string& name, double t) {
  const double tau = 2 * M_PI;
  if (name == "moving")
    return {{{0.5 + 0.22 * std::cos(tau * 0.5 * t), 0.5 + 0.22 * std::sin(tau * 0.5 * t), 0.45}, 0.12},
            {{0.5 + 0.18 * std::cos(tau * (0.5 - 0.7 * t)), 0.5, 0.5 + 0.18 * std::sin(tau * (0.5 - 0.7 * t))}, 0.10},
            {{0.5, 0.5 + 0.2 * std::cos(tau * (0.25 + 0.6 * t)), 0.55 + 0.15 * std::sin(tau * (0.25 + 0.6 * t))}, 0.08}};
  if (name == "merging")
    return {{{0.22 + 0.24 * t, 0.5, 0.5 - 0.04 * t}, 0.12}, {{0.78 - 0.24 * t, 0.5, 0.46 + 0.04 * t}, 0.10}};
  // splitting
  return {{{0.46 - 0.24 * t, 0.5, 0.5}, 0.12},
          {{0.54 + 0.24 * t, 0.5 + 0.05 * t, 0.5}, 0.11},
          {{0.5, 0.5 + 0.25 * t, 0.5 - 0.1 * t}, 0.06 + 0.02 * t}};
}

// The balls of "deforming-<speed>" at frame f: centre c + R (cos a u + sin a v) on the orbit
// plane (u, v), a = a0 + speed / (128 R) f, so that the centre moves `speed` voxels of a 129^3
// grid per frame.
inline std::vector<Ball> deforming_balls_at(double speed, std::size_t f) {
  struct Orbit {
    double radius, phase, direction, ball;
    Point u, v;
  };
  const double r = 1 / std::sqrt(2.0);
  static const Orbit orbits[] = {{0.24, 0.0, 1, 0.12, {{1, 0, 0}}, {{0, 1, 0}}},
                                 {0.20, 2.0, -1, 0.10, {{1, 0, 0}}, {{0, r, r}}},
                                 {0.26, 4.0, 1, 0.09, {{0, 1, 0}}, {{r, 0, -r}}},
                                 {0.16, 1.0, -1, 0.08, {{0, 0, 1}}, {{r, r, 0}}}};
  std::vector<Ball> out;
  for (const Orbit& o : orbits) {
    const double a = o.phase + o.direction * speed / (128 * o.radius) * double(f);
    Point c;
    for (int i = 0; i < 3; ++i) c[i] = 0.5 + o.radius * (std::cos(a) * o.u[i] + std::sin(a) * o.v[i]);
    out.push_back({c, o.ball});
  }
  return out;
}

inline Point enright_velocity(const Point& x, double t) {
  const double px = M_PI * x[0], py = M_PI * x[1], pz = M_PI * x[2];
  const double sx = std::sin(px), sy = std::sin(py), sz = std::sin(pz);
  const double s2x = std::sin(2 * px), s2y = std::sin(2 * py), s2z = std::sin(2 * pz);
  const double c = std::cos(M_PI * t / 3);
  return {{2 * sx * sx * s2y * s2z * c, -s2x * sy * sy * s2z * c, -s2x * s2y * sz * sz * c}};
}

// Advances the backward flow map from time t to t + dt: X_{t+dt}(x) = X_t(x - flow), the
// departure point found by one RK4 step backwards, X_t interpolated trilinearly.
inline std::vector<Point> advance_flow_map(const std::vector<Point>& map, std::size_t n, double t,
                                           double dt) {
  std::vector<Point> out(map.size());
  const double s = double(n - 1);
  auto interpolate = [&](Point y) {
    std::array<std::size_t, 3> i0;
    std::array<double, 3> w;
    for (int a = 0; a < 3; ++a) {
      const double u = std::clamp(y[a] * s, 0.0, s - 1e-9);
      i0[a] = std::size_t(u);
      w[a] = u - double(i0[a]);
    }
    Point r{{0, 0, 0}};
    for (int c = 0; c < 8; ++c) {
      const std::size_t i = i0[0] + (c & 1), j = i0[1] + ((c >> 1) & 1), k = i0[2] + ((c >> 2) & 1);
      const double weight = ((c & 1) ? w[0] : 1 - w[0]) * (((c >> 1) & 1) ? w[1] : 1 - w[1]) *
                            (((c >> 2) & 1) ? w[2] : 1 - w[2]);
      const Point& m = map[i + n * (j + n * k)];
      for (int a = 0; a < 3; ++a) r[a] += weight * m[a];
    }
    return r;
  };
  auto along = [](const Point& x, const Point& v, double h) {
    return Point{{x[0] + h * v[0], x[1] + h * v[1], x[2] + h * v[2]}};
  };
  const double t1 = t + dt;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const Point x{{double(i) / s, double(j) / s, double(k) / s}};
        // RK4 backwards in time from t1 to t.
        const Point k1 = enright_velocity(x, t1);
        const Point k2 = enright_velocity(along(x, k1, -dt / 2), t1 - dt / 2);
        const Point k3 = enright_velocity(along(x, k2, -dt / 2), t1 - dt / 2);
        const Point k4 = enright_velocity(along(x, k3, -dt), t);
        Point departure;
        for (int a = 0; a < 3; ++a)
          departure[a] = x[a] - dt / 6 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a]);
        out[i + n * (j + n * k)] = interpolate(departure);
      }
  return out;
}

}  // namespace internal

/// The sequence `name` (one of generated_sequence_names()) on an n^3 grid, `frames` frames.
inline Generated_sequence generate_sequence(const std::string& name, std::size_t n, std::size_t frames) {
  if (n < 9 || frames < 1) throw std::invalid_argument("a generated sequence needs n >= 9 and a frame");
  const auto& names = generated_sequence_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument("unknown sequence '" + name +
                                "' (moving, merging, splitting, advected, deforming-2, deforming-4, deforming-8)");
  Generated_sequence out;
  out.name = name;
  out.isovalue = 0;
  out.inside = ic::Inside::below;
  if (name.rfind("deforming-", 0) == 0) {
    const double speed = std::stod(name.substr(10));
    for (std::size_t f = 0; f < frames; ++f)
      out.volumes.push_back(internal::metaballs(n, internal::deforming_balls_at(speed, f), 0.06));
    return out;
  }
  if (name != "advected") {
    for (std::size_t f = 0; f < frames; ++f) {
      const double t = double(f) / 19;
      out.volumes.push_back(internal::metaballs(n, internal::balls_at(name, t)));
    }
    return out;
  }
  const double dt = 0.3 / 19;
  const double scale = double(n - 1);  // phi in voxels
  std::vector<internal::Point> map(n * n * n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        map[i + n * (j + n * k)] = {{double(i) / scale, double(j) / scale, double(k) / scale}};
  for (std::size_t f = 0; f < frames; ++f) {
    if (f > 0) map = internal::advance_flow_map(map, n, double(f - 1) * dt, dt);
    ic::Scalar_grid g;
    g.dims = {{n, n, n}};
    g.values.resize(map.size());
    for (std::size_t i = 0; i < map.size(); ++i) {
      const auto& X = map[i];
      const double d = std::sqrt((X[0] - 0.35) * (X[0] - 0.35) + (X[1] - 0.35) * (X[1] - 0.35) +
                                 (X[2] - 0.35) * (X[2] - 0.35));
      g.values[i] = float((d - 0.15) * scale);
    }
    out.volumes.push_back(std::move(g));
  }
  return out;
}

}  // namespace isocodec

#endif
