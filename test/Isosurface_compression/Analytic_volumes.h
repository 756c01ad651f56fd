// SPDX-License-Identifier: LGPL-3.0-or-later
// Analytic test volumes: signed distances of spheres and tori, a gyroid, random sign fields.
#ifndef ISOSURFACE_COMPRESSION_TEST_ANALYTIC_VOLUMES_H
#define ISOSURFACE_COMPRESSION_TEST_ANALYTIC_VOLUMES_H

#include <CGAL/Isosurface_compression/Sign_grid.h>

#include <cmath>
#include <cstddef>
#include <random>

namespace test_volumes {

namespace ic = CGAL::Isosurface_compression;

template <class F>
ic::Scalar_grid sample(std::size_t nx, std::size_t ny, std::size_t nz, F&& f) {
  ic::Scalar_grid g;
  g.dims = {{nx, ny, nz}};
  g.values.resize(nx * ny * nz);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        g.values[i + nx * (j + ny * k)] = float(f(double(i), double(j), double(k)));
  return g;
}

// Signed distance to a sphere (negative inside): use with Inside::below, isovalue 0.
inline ic::Scalar_grid sphere(std::size_t n, double radius) {
  const double c = 0.5 * double(n - 1) + 0.1;
  return sample(n, n, n, [&](double x, double y, double z) {
    return std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c)) - radius;
  });
}

inline ic::Scalar_grid torus(std::size_t n, double major, double minor) {
  const double c = 0.5 * double(n - 1) + 0.13;
  return sample(n, n, n, [&](double x, double y, double z) {
    const double q = std::sqrt((x - c) * (x - c) + (y - c) * (y - c)) - major;
    return std::sqrt(q * q + (z - c) * (z - c)) - minor;
  });
}

// The solid g < 0 of a gyroid g, closed smoothly inside a ball (g + 3 (|x - c| / r)^8 > 1.5
// outside it): many handles; `period` in voxels.
inline ic::Scalar_grid gyroid(std::size_t n, double period) {
  const double w = 2 * M_PI / period, c = 0.5 * double(n - 1), r = 0.45 * double(n - 1);
  return sample(n, n, n, [&](double x, double y, double z) {
    const double g = std::sin(w * x) * std::cos(w * y) + std::sin(w * y) * std::cos(w * z) +
                     std::sin(w * z) * std::cos(w * x);
    const double d2 = ((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c)) / (r * r);
    return g + 3 * d2 * d2 * d2 * d2;
  });
}

// Independent random values in [-1, 1]: isovalue t gives inside fraction (1 + t) / 2 below t.
inline ic::Scalar_grid random_field(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  return sample(n, n, n, [&](double, double, double) { return u(rng); });
}

}  // namespace test_volumes

#endif
