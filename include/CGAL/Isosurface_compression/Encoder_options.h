// SPDX-License-Identifier: LGPL-3.0-or-later
// The options of the isosurface encoder and their check: quantization steps (in voxels, the
// tangential step = tangential_factor * normal step) or a rate target, the coding mode and,
// for motion prediction, the frame order (GOP, B-frames), the block motion search and the likelihood ellipsoid of the vertex
// prediction. check_options() refuses what the stream cannot represent or the coder cannot
// use.
#ifndef CGAL_ISOSURFACE_COMPRESSION_ENCODER_OPTIONS_H
#define CGAL_ISOSURFACE_COMPRESSION_ENCODER_OPTIONS_H

#include <CGAL/Isosurface_compression/Errors.h>

#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Isosurface_compression {

/// Smallest step the codec accepts (keeps every quantized residual below 2^24).
constexpr double min_quantization_step = 1e-6;

/// Most B-frames between two reference frames.
constexpr std::size_t max_b_frames = 16;

/// Block motion estimation (internal/Motion_estimation.h).
struct Motion_options {
  /// Macroblock edge in voxels.
  unsigned block_size = 16;
  /// Smallest block of a macroblock's octree split, in voxels (block_size / 2^k; block_size:
  /// fixed-size blocks).
  unsigned min_block_size = 4;
  /// Range of the integer search, in voxels per axis (at most 64).
  int search_radius = 32;
  /// Coarse-to-fine search over downsampled distances where the predictive search fails.
  bool hierarchical_search = true;
  /// Vertices of a block used by the integer search.
  std::size_t search_samples = 32;
  /// Gauss-Newton iterations at most.
  int max_iterations = 20;
  /// RMS registration error (voxels) above which a block gets no motion vector.
  double max_registration_error = 0.25;
  /// P- and B-frames: leaves of 8^3 voxels or more may move by an affine map (a vector and a
  /// 3 x 3 matrix, per reference) where the rate model finds that cheaper than translations,
  /// and each P- and B-frame is also coded with translations only and the smaller coding kept;
  /// false: translations only.
  bool affine_motion = true;
};

/// Radii of the likelihood ellipsoid of the vertex prediction (internal/Vertex_prediction.h)
/// in voxels: the expected normal and tangential errors.
struct Likelihood_ellipsoid {
  double normal_radius = 0.5;
  double tangential_radius = 1.0;
};

/// Frame-by-frame: every frame an I-frame; motion prediction: P-frames where they pay.
enum class Coding_mode { frame_by_frame, motion_prediction };

struct Encoder_options {
  /// Quantization step of the normal residual component, in voxels.
  double normal_step = 1.0 / 32;
  /// Tangential step = tangential_factor * normal step (>= 1).
  double tangential_factor = 4;
  /// If > 0, the target bits per vertex (all sections); overrides normal_step. Frame-by-frame
  /// coding only (a P-frame's rate depends on the previous frame's step).
  double bits_per_vertex = 0;
  Coding_mode mode = Coding_mode::motion_prediction;
  /// Motion prediction: an I-frame every `gop` frames (0: only the first frame is forced).
  std::size_t gop = 0;
  /// Motion prediction: B-frames between two reference frames (Encoder.h: the frame order).
  std::size_t b_frames = 0;
  /// Quantization step of the motion vector components, in voxels.
  double motion_step = 1.0 / 64;
  /// P-frames: code the connectivity in the contexts of the motion-compensated predicted
  /// signs (internal/Sign_prediction.h); false: statically, as the text does.
  bool predicted_sign_contexts = true;
  /// P-frames: predict the tangential components of the predicted vertices too
  /// (internal/Vertex_prediction.h); false: the normal component only, as the text does.
  bool tangential_prediction = true;
  Motion_options motion;
  Likelihood_ellipsoid ellipsoid;
};

/// Throws Invalid_input naming the first option out of its range.
inline void check_options(const Encoder_options& o) {
  if (!(o.normal_step >= min_quantization_step && o.normal_step <= 1))
    throw Invalid_input("normal quantization step must be in [1e-6, 1] voxel");
  if (!(o.tangential_factor >= 1) || !(o.normal_step * o.tangential_factor <= 1))
    throw Invalid_input("tangential factor must be >= 1 and the tangential step <= 1 voxel");
  if (!(o.bits_per_vertex >= 0) || !std::isfinite(o.bits_per_vertex))
    throw Invalid_input("bits per vertex must be a finite number >= 0");
  if (o.bits_per_vertex > 0 && o.mode == Coding_mode::motion_prediction)
    throw Invalid_input("a bits-per-vertex target needs frame-by-frame coding; give a step instead");
  if (o.b_frames > max_b_frames) throw Invalid_input("at most 16 B-frames between two reference frames");
  if (!(o.motion_step >= min_quantization_step && o.motion_step <= 1))
    throw Invalid_input("motion quantization step must be in [1e-6, 1] voxel");
  if (o.motion.block_size < 2 || o.motion.block_size > 128)
    throw Invalid_input("macroblock size must be in 2..128 voxels");
  if (o.motion.min_block_size < 2 || o.motion.block_size % o.motion.min_block_size != 0 ||
      ((o.motion.block_size / o.motion.min_block_size) & (o.motion.block_size / o.motion.min_block_size - 1)) != 0)
    throw Invalid_input("the smallest block size must be at least 2 voxels and the macroblock size divided by a "
                        "power of two");
  if (o.motion.search_radius < 0 || o.motion.search_radius > 64 || o.motion.search_samples == 0 ||
      o.motion.max_iterations < 0 || !(o.motion.max_registration_error > 0))
    throw Invalid_input("bad motion search parameters");
  if (!(o.ellipsoid.normal_radius > 0 && o.ellipsoid.normal_radius <= 4) ||
      !(o.ellipsoid.tangential_radius > 0 && o.ellipsoid.tangential_radius <= 4))
    throw Invalid_input("likelihood ellipsoid radii must be in (0, 4] voxels");
}

}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
