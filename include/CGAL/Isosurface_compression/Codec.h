// SPDX-License-Identifier: LGPL-3.0-or-later
// The isosurface codec, all of its public headers: a sequence of (volume, isovalue) frames to
// one stream and back.
//
// An I-frame is coded statically (Lee, Desbrun, Schroeder 2003; Static_encoder.h,
// Static_decoder.h): sign grid -> octree -> connectivity streams; dual-contouring vertices of
// the crossed grid cells -> local-frame residuals; all in the container of Stream.h. Decoding
// may stop after any octree level. With Coding_mode::motion_prediction (Encoder.h) each frame
// after the first is also coded as a P-frame predicted by block motion from the previous
// decoded frame, and the smaller coding is kept; decode_frame() (Decoder.h) decodes either
// type, Sequence_decoder (Sequence_decoder.h) a stream in order. Encoder_options.h holds the
// options, Frame_statistics.h what the encoder reports, Motion_statistics.h what a P- or
// B-frame's motion section holds (read from the stream alone); internal/ the coding stages.
#ifndef CGAL_ISOSURFACE_COMPRESSION_CODEC_H
#define CGAL_ISOSURFACE_COMPRESSION_CODEC_H

#include <CGAL/Isosurface_compression/Decoder.h>
#include <CGAL/Isosurface_compression/Encoder.h>
#include <CGAL/Isosurface_compression/Encoder_options.h>
#include <CGAL/Isosurface_compression/Frame_statistics.h>
#include <CGAL/Isosurface_compression/Motion_statistics.h>
#include <CGAL/Isosurface_compression/Sequence_decoder.h>
#include <CGAL/Isosurface_compression/Static_decoder.h>
#include <CGAL/Isosurface_compression/Static_encoder.h>
#include <CGAL/Isosurface_compression/Stream.h>

#endif
