// SPDX-License-Identifier: LGPL-3.0-or-later
// Adaptive binary arithmetic (range) coding with contexts.
//
// Written here because Debian ships no maintained library exposing a context-indexed
// adaptive binary coder under a suitable licence. The range coder is the carry-propagating
// scheme of LZMA (32-bit range, 64-bit low, byte output with a cache for carries): a bit
// with probability p0 of being 0 splits the range at bound = (range >> 16) * p0. Each context
// is an Adaptive_bit_model: counts n0, n1 with the Krichevsky-Trofimov estimate
//   p0 = (n0 + 1/2) / (n0 + n1 + 1),
// both counts halved when their sum reaches 8192 (adaptivity). A bit b then costs
// -log2 p_b + O(2^-16) bits, so a stream costs its empirical adaptive entropy plus 5 bytes.
// The decoder reads exactly the bytes the encoder wrote; reading past the end of its buffer
// throws Corrupt_stream.
#ifndef CGAL_ISOSURFACE_COMPRESSION_INTERNAL_BINARY_ARITHMETIC_CODER_H
#define CGAL_ISOSURFACE_COMPRESSION_INTERNAL_BINARY_ARITHMETIC_CODER_H

#include <CGAL/Isosurface_compression/Errors.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Isosurface_compression {
namespace internal {

/// One coding context: an adaptive estimate of the probability of a 0 bit.
class Adaptive_bit_model {
public:
  /// P(0) scaled to 16 bits, in [1, 65535].
  std::uint32_t probability_of_zero() const {
    const std::uint32_t p = ((2u * n0_ + 1u) << 16) / (2u * (n0_ + n1_) + 2u);
    return std::clamp<std::uint32_t>(p, 1u, 65535u);
  }
  void update(bool bit) {
    (bit ? n1_ : n0_) += 1;
    if (n0_ + n1_ >= limit) {
      n0_ = (n0_ + 1) / 2;
      n1_ = (n1_ + 1) / 2;
    }
  }

private:
  static constexpr std::uint32_t limit = 8192;
  std::uint32_t n0_ = 0, n1_ = 0;
};

class Range_encoder {
public:
  void encode(bool bit, Adaptive_bit_model& model) {
    const std::uint32_t bound = (range_ >> 16) * model.probability_of_zero();
    if (!bit) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    model.update(bit);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      shift_low();
    }
  }
  /// Flushes the coder and returns the bytes; the encoder is then spent.
  std::vector<std::uint8_t> finish() {
    for (int i = 0; i < 5; ++i) shift_low();
    return std::move(out_);
  }

private:
  void shift_low() {
    if (std::uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const std::uint8_t carry = std::uint8_t(low_ >> 32);
      std::uint8_t temp = cache_;
      do {
        out_.push_back(std::uint8_t(temp + carry));
        temp = 0xFF;
      } while (--cache_size_ != 0);
      cache_ = std::uint8_t(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  std::uint64_t cache_size_ = 1;
  std::vector<std::uint8_t> out_;
};

class Range_decoder {
public:
  /// Decodes from [data, data + size); the buffer must outlive the decoder.
  Range_decoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
    if (next_byte() != 0) throw Corrupt_stream("arithmetic-coded section does not start with 0");
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next_byte();
  }
  bool decode(Adaptive_bit_model& model) {
    const std::uint32_t bound = (range_ >> 16) * model.probability_of_zero();
    bool bit;
    if (code_ < bound) {
      range_ = bound;
      bit = false;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = true;
    }
    model.update(bit);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | next_byte();
    }
    return bit;
  }
  std::size_t bytes_read() const { return position_; }

private:
  std::uint32_t next_byte() {
    if (position_ >= size_) throw Corrupt_stream("arithmetic-coded section is truncated");
    return data_[position_++];
  }
  const std::uint8_t* data_;
  std::size_t size_, position_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu, code_ = 0;
};

/// The coding direction as a policy, so that one traversal serves encoder and decoder:
/// code(value, model) encodes `value` and returns it, or ignores it and returns the decoded bit.
struct Bit_encoder {
  Range_encoder coder;
  bool code(bool value, Adaptive_bit_model& model) {
    coder.encode(value, model);
    return value;
  }
};
struct Bit_decoder {
  Range_decoder coder;
  bool code(bool, Adaptive_bit_model& model) { return coder.decode(model); }
};

/// Contexts of a signed integer: zero flag, sign, exp-Golomb prefix (unary, one context per
/// position) and suffix bits (one context per position).
struct Integer_models {
  static constexpr unsigned max_prefix = 24;
  Adaptive_bit_model zero, sign;
  Adaptive_bit_model prefix[max_prefix + 1], suffix[max_prefix];
};

/// Codes a signed integer |v| < 2^24: zero flag; sign; then |v| as an Elias-gamma code
/// (b = floor(log2 |v|) in unary, then the b low bits of |v|), every bit context-coded.
template <class Coder>
std::int32_t code_integer(Coder& coder, std::int32_t v, Integer_models& m) {
  if (!coder.code(v == 0, m.zero)) {
    const bool negative = coder.code(v < 0, m.sign);
    const std::uint32_t mag = std::uint32_t(v < 0 ? -std::int64_t(v) : v);
    const std::uint32_t x = mag;
    unsigned bits = 0;
    while (bits < Integer_models::max_prefix && (x >> (bits + 1)) != 0) ++bits;
    unsigned b = 0;
    while (b < Integer_models::max_prefix && coder.code(b < bits, m.prefix[b])) ++b;
    if (b == Integer_models::max_prefix) throw Corrupt_stream("integer code out of range");
    std::uint32_t r = 1;
    for (unsigned i = b; i-- > 0;) r = (r << 1) | std::uint32_t(coder.code((x >> i) & 1u, m.suffix[i]));
    return negative ? -std::int32_t(r) : std::int32_t(r);
  }
  return 0;
}

}  // namespace internal
}  // namespace Isosurface_compression
}  // namespace CGAL

#endif
