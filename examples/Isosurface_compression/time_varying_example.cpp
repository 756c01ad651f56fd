// SPDX-License-Identifier: LGPL-3.0-or-later
// Time-varying coding: five frames of a moving sphere encoded with motion prediction (each
// frame after the first a P- or B-frame where that is smaller than static coding) and decoded
// in coding order by a Sequence_decoder, which keeps the reference frames the next P- and
// B-frames predict from.
#include <CGAL/Isosurface_compression/Encoder.h>
#include <CGAL/Isosurface_compression/Sequence_decoder.h>

#include <cmath>
#include <iostream>
#include <vector>

namespace ic = CGAL::Isosurface_compression;

int main() {
  // 40^3 volumes of signed distances to a sphere of radius 10 voxels moving 0.7 voxel per frame.
  std::vector<ic::Scalar_grid> volumes(5);
  for (std::size_t f = 0; f < volumes.size(); ++f) {
    const double c = 18 + 0.7 * double(f);
    volumes[f].dims = {{40, 40, 40}};
    for (std::size_t k = 0; k < 40; ++k)
      for (std::size_t j = 0; j < 40; ++j)
        for (std::size_t i = 0; i < 40; ++i)
          volumes[f].values.push_back(float(std::hypot(i - c, j - 19.5, k - 19.5) - 10));
  }
  std::vector<ic::Volume_frame> frames;
  for (const ic::Scalar_grid& v : volumes) frames.push_back({&v, 0.0});

  ic::Encoder_options options;
  options.mode = ic::Coding_mode::motion_prediction;  // the default
  const ic::Encoded_stream stream = ic::encode_isosurfaces(frames, ic::Inside::below, options);

  const ic::Stream_contents contents = ic::read_stream(stream.bytes.data(), stream.bytes.size());
  ic::Sequence_decoder decoder(contents.header);
  for (std::size_t i = 0; i < contents.frames.size(); ++i) {
    const ic::Decoded_frame decoded = decoder.decode(contents.frames[i]);
    const ic::Frame_statistics& s = stream.frames[i];
    const char* type = s.type == ic::Frame_type::intra ? "I" : s.type == ic::Frame_type::predicted ? "P" : "B";
    std::cout << "frame " << s.display_index << ": " << type << "-frame, "
              << decoded.mesh.points.size() << " vertices, " << decoded.mesh.triangles.size() << " faces, "
              << s.section_bytes() << " bytes, " << s.predicted_vertices << " vertices predicted\n";
  }
  std::cout << "stream: " << stream.bytes.size() << " bytes\n";
}
