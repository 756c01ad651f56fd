// SPDX-License-Identifier: LGPL-3.0-or-later
// The quantizer of predicted residuals: uniform decision thresholds, Lloyd reconstruction.
//
// A prediction residual e (in units of the normal step) is mapped to q = round(e) and coded
// by entropy coding, for which uniform thresholds are the rate-optimal choice at these rates;
// the reconstruction level of each index is then placed by Lloyd's centroid condition,
//   level(q) = E[e | round(e) = q] = sign(q) (|q| - offset_|q|),
// measured by the encoder on the frame's residuals and sent with it (offset_k for
// k = 1 .. levels, in 1/256 step, |offset| < 1/2; level(0) = 0 and |q| > levels stay on the
// uniform grid). Prediction residuals are peaked with few outliers, so their centroids lie
// well inside the intervals and the reconstruction error falls below the uniform one. Every
// reconstruction lies in its interval, so |e - level(q)| < 1 step.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_LLOYD_QUANTIZER_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_LLOYD_QUANTIZER_H

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

class Lloyd_quantizer {
public:
  static constexpr int levels = 4;
  static constexpr double offset_unit = 1.0 / 256;

  Lloyd_quantizer() { offsets_.fill(0); }
  explicit Lloyd_quantizer(const std::array<std::int8_t, levels>& offsets) : offsets_(offsets) {}

  /// Fits the offsets to residuals `e` (in steps) by the centroid condition.
  static Lloyd_quantizer fit(const std::vector<double>& e) {
    std::array<double, levels> sum{};
    std::array<std::size_t, levels> count{};
    for (double x : e) {
      const long k = std::labs(index(x));
      if (k >= 1 && k <= levels) {
        sum[std::size_t(k - 1)] += std::abs(x);
        ++count[std::size_t(k - 1)];
      }
    }
    std::array<std::int8_t, levels> offsets{};
    for (int k = 0; k < levels; ++k)
      if (count[std::size_t(k)] > 0) {
        const double centroid = sum[std::size_t(k)] / double(count[std::size_t(k)]);
        offsets[std::size_t(k)] =
            std::int8_t(std::clamp(std::lround((k + 1 - centroid) / offset_unit), -127L, 127L));
      }
    return Lloyd_quantizer(offsets);
  }

  static long index(double e) { return std::lround(e); }

  double reconstruct(long q) const {
    const long k = std::labs(q);
    if (k == 0 || k > levels) return double(q);
    const double level = double(k) - offset_unit * offsets_[std::size_t(k - 1)];
    return q < 0 ? -level : level;
  }

  const std::array<std::int8_t, levels>& offsets() const { return offsets_; }

private:
  std::array<std::int8_t, levels> offsets_;
};

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
