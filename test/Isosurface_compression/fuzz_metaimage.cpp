// SPDX-License-Identifier: LGPL-3.0-or-later
// libFuzzer target of the MetaImage reader of isocodec (examples/Isosurface_compression/
// Volume_io.h): the input is a header, and with ElementDataFile = LOCAL and CompressedData =
// True the compressed samples after it. The reader must either refuse it with `Bad_input` (any
// other exception, a crash, a sanitizer report or an allocation beyond what the input can
// expand to is a failure) or return frames whose sizes match the header, checked with aborts.
#include "Volume_io.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

void assert_invariant(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "reader invariant violated: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::istringstream in(bytes);
  try {
    const isocodec::Metaimage_header h = isocodec::parse_metaimage_header(in, "fuzz");
    const auto& d = h.layout.dims;
    assert_invariant(d[0] > 0 && d[1] > 0 && d[2] > 0 && h.frames > 0, "an empty volume was accepted");
    if (!h.compressed || h.data_file != "LOCAL") return 0;
    assert_invariant(h.layout.offset <= bytes.size(), "the data starts beyond the input");
    const std::vector<unsigned char> packed(bytes.begin() + std::ptrdiff_t(h.layout.offset), bytes.end());
    const std::vector<isocodec::Scalar_grid> frames = isocodec::decode_compressed_metaimage(h, packed, "fuzz");
    assert_invariant(frames.size() == h.frames, "a frame count other than the header's");
    for (const isocodec::Scalar_grid& f : frames)
      assert_invariant(f.dims == d && f.values.size() == d[0] * d[1] * d[2], "a frame of the wrong size");
  } catch (const isocodec::Bad_input&) {
  }
  return 0;
}
