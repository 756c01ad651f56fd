// SPDX-License-Identifier: LGPL-3.0-or-later
// Typed errors of the isosurface codec. Every failure of the library is one of these two:
// the caller (e.g. the isocodec tool) maps them to a message and exit code 1.
#ifndef CGAL_ISOSURFACE_COMPRESSION_ERRORS_H
#define CGAL_ISOSURFACE_COMPRESSION_ERRORS_H

#include <stdexcept>

namespace CGAL {
namespace Isosurface_compression {

/// The input volume, isovalue or option is unusable (wrong size, NaN, empty surface, ...).
struct Invalid_input : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A stream is truncated, corrupted or not a codec stream at all.
struct Corrupt_stream : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
