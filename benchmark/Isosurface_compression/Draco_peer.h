// SPDX-License-Identifier: LGPL-3.0-or-later
// Draco, the mesh-compression peer of the benchmark, behind a small interface (its own
// translation unit: Draco's DT_* enumerators clash with the NIfTI headers' macros).
#ifndef ISOSURFACE_COMPRESSION_BENCHMARK_DRACO_PEER_H
#define ISOSURFACE_COMPRESSION_BENCHMARK_DRACO_PEER_H

#include <CGAL/Isosurface_compression/internal/Contouring.h>

#include <cstddef>

struct Draco_result {
  std::size_t bytes = 0;
  double encode_seconds = 0, decode_seconds = 0;
  CGAL::Isosurface_compression::Triangle_soup decoded;
};

/// Encodes `mesh` with Draco (best-compression speed 0, `bits` position quantization bits)
/// and decodes it again.
Draco_result draco_round_trip(const CGAL::Isosurface_compression::Triangle_soup& mesh, int bits);

#endif
