// SPDX-License-Identifier: LGPL-3.0-or-later
// libFuzzer target of the stream decoder. The checksum is recomputed over each input first,
// so that mutations reach the parser and the arithmetic decoders instead of stopping at the
// checksum test. Grids above 65^3 are skipped: their decoding is legitimately slow on
// hostile data (bounded by the grid and the declared vertex count), which the fuzzer would
// report as timeouts; the unit tests cover large grids.
//
// Any input must either be refused (Corrupt_stream, Invalid_input) or decode to something
// that satisfies the format's invariants; a violation aborts with a message, which libFuzzer
// reports as a failure:
// - the container is canonical: re-serializing what was read gives the input bytes back;
// - frames are decoded in coding order by a Sequence_decoder (P-frames predicted from the
//   reference frame before, B-frames from the two before), which after a refused reference
//   frame must refuse P- and B-frames until the next I-frame; in display order, a second
//   Sequence_decoder outputs each decoded frame once;
// - a full decode has exactly the declared vertex count, and is deterministic;
// - every decoded mesh (full or progressive) has finite points inside the grid box (a vertex
//   lies in its cell up to half a quantization step per axis, at most 0.87 voxel) and
//   triangles of three distinct, valid vertex indices;
// - the motion statistics of a frame (Motion_statistics.h, read without its references, as
//   `isocodec info` does) are refused or ordered (affine leaves <= leaves with a vector <=
//   leaves <= unit blocks, unit blocks in affine leaves <= predicted ones <= unit blocks), and
//   zero for an I-frame.
#include <CGAL/Isosurface_compression/Codec.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

namespace ic = CGAL::Isosurface_compression;

// Aborts on a violation (unlike assert(), never compiled out); libFuzzer reports it as a crash.
void assert_invariant(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "decoder invariant violated: %s\n", what);
  std::abort();
}

void assert_valid_mesh(const ic::Triangle_soup& mesh, int exponent) {
  // The grid box [0, 2^n] plus the decoder's margin (check_inside_grid: at most
  // sqrt(1.125^2 + 0.5) = 1.33 voxels for steps up to a voxel).
  const double margin = 1.35, extent = double(1u << exponent) + margin;
  for (const auto& p : mesh.points)
    for (double x : p)
      assert_invariant(std::isfinite(x) && x >= -margin && x <= extent, "a point outside the grid box");
  for (const auto& t : mesh.triangles) {
    for (std::uint32_t v : t) assert_invariant(v < mesh.points.size(), "a dangling vertex index");
    assert_invariant(t[0] != t[1] && t[1] != t[2] && t[2] != t[0], "a triangle repeating a vertex");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    const std::uint32_t crc = ic::internal::crc32_of(bytes.data(), bytes.size() - 4);
    std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
  }
  try {
    const ic::Stream_contents s = ic::read_stream(bytes.data(), bytes.size());
    assert_invariant(ic::write_stream(s) == bytes, "re-serializing the stream changes its bytes");
    if (s.header.exponent > 6) return 0;
    ic::Sequence_decoder decoder(s.header), again(s.header), displayed(s.header);
    bool resynchronizing = false;
    std::size_t decoded = 0, shown = 0;
    for (const ic::Frame_record& f : s.frames) {
      try {
        shown += displayed.decode_in_display_order(f).size();
      } catch (const ic::Corrupt_stream&) {
      }
      try {
        const ic::Motion_statistics m = ic::motion_statistics(s.header, f);
        assert_invariant(m.affine_leaves <= m.motion_leaves && m.motion_leaves <= m.leaves && m.leaves <= m.blocks &&
                             m.predicted_blocks <= m.blocks && m.affine_blocks <= m.predicted_blocks,
                         "motion statistics out of order");
        assert_invariant(f.type != ic::Frame_type::intra || m.blocks == 0, "motion statistics of an I-frame");
      } catch (const ic::Corrupt_stream&) {
      }
      try {
        const ic::Decoded_frame progressive = ic::decode_frame(s.header, f, 2);
        assert_valid_mesh(progressive.mesh, s.header.exponent);
        const ic::Decoded_frame full = decoder.decode(f);
        ++decoded;
        assert_invariant(!resynchronizing || f.type == ic::Frame_type::intra,
                         "a P- or B-frame decoded after a refused reference frame");
        if (f.reference) resynchronizing = false;
        assert_valid_mesh(full.mesh, s.header.exponent);
        assert_invariant(full.mesh.points.size() == f.vertex_count, "the vertex count differs from the declared one");
        const ic::Decoded_frame repeated = again.decode(f);
        assert_invariant(repeated.mesh.points == full.mesh.points && repeated.mesh.triangles == full.mesh.triangles,
               "decoding the same frame twice differs");
      } catch (const ic::Corrupt_stream&) {
        if (!f.reference) continue;  // a non-reference frame changes no decoder state
        resynchronizing = true;
        again = ic::Sequence_decoder(s.header);
      }
    }
    shown += displayed.flush().size();
    assert_invariant(shown == decoded, "the display-order decoder outputs another number of frames");
  } catch (const ic::Corrupt_stream&) {
  } catch (const ic::Invalid_input&) {
  }
  return 0;
}
