// SPDX-License-Identifier: LGPL-3.0-or-later
// Typed errors of the isosurface codec. Every failure of the library is one of these two, and
// both are the library's invalid-input type: the caller (e.g. the isocodec tool) maps them to a
// message and exit code 1.
#ifndef CGAL_ISOSURFACE_COMPRESSION_ERRORS_H
#define CGAL_ISOSURFACE_COMPRESSION_ERRORS_H

#include <CGAL/Deformable_shape_analysis/Invalid_input.h>

namespace CGAL {
namespace Isosurface_compression {

/// The input volume, isovalue or option is unusable (wrong size, NaN, empty surface, ...).
using Invalid_input = Deformable_shape_analysis::Invalid_input;

/// A stream is truncated, corrupted or not a codec stream at all.
struct Corrupt_stream : Invalid_input {
  using Invalid_input::Invalid_input;
};

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
