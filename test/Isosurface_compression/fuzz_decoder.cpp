// SPDX-License-Identifier: LGPL-3.0-or-later
// libFuzzer target of the stream decoder. The checksum is recomputed over each input first,
// so that mutations reach the parser and the arithmetic decoders instead of stopping at the
// checksum test. Grids above 65^3 are skipped: their decoding is legitimately slow on
// hostile data (bounded by the grid and the declared vertex count), which the fuzzer would
// report as timeouts; the unit tests cover large grids.
#include <CGAL/Isosurface_compression/Codec.h>

#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ic = CGAL::Isosurface_compression;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    const std::uint32_t crc = ic::internal::crc32_of(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  }
  try {
    const ic::Stream_contents s = ic::read_stream(bytes.data(), bytes.size());
    if (s.header.exponent > 6) return 0;
    for (const ic::Frame_record& f : s.frames)
      for (int level : {2, -1}) {
        const ic::Decoded_frame d = ic::decode_frame(s.header, f, level);
        for (const auto& t : d.mesh.triangles)
          for (std::uint32_t v : t)
            if (v >= d.mesh.points.size()) __builtin_trap();  // a dangling index is a bug
      }
  } catch (const ic::Corrupt_stream&) {
  } catch (const ic::Invalid_input&) {
  }
  return 0;
}
