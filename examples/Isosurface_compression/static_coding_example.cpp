// SPDX-License-Identifier: LGPL-3.0-or-later
// Static coding of one isosurface: a sampled sphere encoded to a stream and decoded, in full
// and progressively (after a coarser octree level). It includes only the static-coding
// headers: none of the time-varying coder is compiled in.
#include <CGAL/Isosurface_compression/Static_decoder.h>
#include <CGAL/Isosurface_compression/Static_encoder.h>
#include <CGAL/Isosurface_compression/Stream.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

namespace ic = CGAL::Isosurface_compression;

int main() {
  // A 48^3 volume of signed distances to a sphere of radius 17 voxels: inside below 0.
  ic::Scalar_grid volume;
  volume.dims = {{48, 48, 48}};
  for (std::size_t k = 0; k < 48; ++k)
    for (std::size_t j = 0; j < 48; ++j)
      for (std::size_t i = 0; i < 48; ++i)  // values[i + nx * (j + ny * k)]
        volume.values.push_back(float(std::hypot(i - 23.5, j - 23.5, k - 23.5) - 17));
  const double isovalue = 0;

  // Encoding: the frame, then a one-frame stream.
  const ic::Signed_field field(volume, isovalue, ic::Inside::below);
  ic::Encoder_options options;  // normal step 1/32 voxel, tangential step 4 times that
  const ic::Encoded_frame frame = ic::encode_frame(field, isovalue, options);
  const ic::Stream_contents contents{ic::stream_header(volume, ic::Inside::below), {frame.record}};
  const std::vector<std::uint8_t> bytes = ic::write_stream(contents);

  // Decoding, in full and after two octree levels fewer (lattice units; to_world() scales).
  const ic::Stream_contents stream = ic::read_stream(bytes.data(), bytes.size());
  const ic::Decoded_frame full = ic::decode_static_frame(stream.header, stream.frames[0]);
  const int level = stream.header.exponent - 2;
  const ic::Decoded_frame coarse = ic::decode_static_frame(stream.header, stream.frames[0], level);

  std::cout << "stream: " << bytes.size() << " bytes\n"
            << "decoded: " << full.mesh.points.size() << " vertices, " << full.mesh.triangles.size() << " faces\n"
            << "after octree level " << level << ": " << coarse.mesh.points.size() << " vertices, "
            << coarse.mesh.triangles.size() << " faces\n";
  // The decoder reconstructs exactly the positions the encoder predicted for it.
  return full.mesh.points == frame.decoded_positions ? 0 : 1;
}
