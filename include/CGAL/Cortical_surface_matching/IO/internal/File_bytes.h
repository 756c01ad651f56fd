// SPDX-License-Identifier: LGPL-3.0-or-later
// Whole-file reading with transparent gzip, bounds-checked endian-aware binary parsing, file
// writing (gzip when the name ends in .gz), and the per-vertex count check shared by readers.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_FILE_BYTES_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_FILE_BYTES_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {
namespace internal {

inline bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

/// The lower-case extension of `path` without a trailing ".gz" ("lh.white.gz" -> ".white").
inline std::string extension_without_gz(const std::string& path) {
  std::filesystem::path p(path);
  if (ends_with(path, ".gz")) p = p.stem();
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

inline bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

/// The decompressed content of `path` (zlib's gzread passes plain files through unchanged).
/// Throws `Io_error` when the file is missing, empty, unreadable or a corrupt/truncated gzip.
inline std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Io_error(path, "no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw Io_error(path, "the file is empty");
  gzFile in = gzopen(path.c_str(), "rb");
  if (!in) throw Io_error(path, "cannot open the file");
  std::string bytes;
  std::vector<char> buffer(1 << 20);
  for (;;) {
    const int n = gzread(in, buffer.data(), static_cast<unsigned>(buffer.size()));
    if (n < 0) {
      int code = 0;
      const std::string message = gzerror(in, &code);
      gzclose(in);
      throw Io_error(path, "corrupt compressed data (" + message + ")");
    }
    if (n == 0) break;
    bytes.append(buffer.data(), static_cast<std::size_t>(n));
  }
  int code = 0;
  const char* message = gzerror(in, &code);
  const std::string text = message ? message : "";
  gzclose(in);
  if (code != Z_OK && code != Z_STREAM_END)
    throw Io_error(path, "corrupt or truncated compressed data (" + text + ")");
  if (bytes.empty()) throw Io_error(path, "the file is empty after decompression");
  return bytes;
}

/// Writes `bytes` to `path`, gzip-compressed when `path` ends in ".gz". Throws `Io_error`.
inline void write_file_bytes(const std::string& path, const std::string& bytes) {
  if (ends_with(path, ".gz")) {
    gzFile out = gzopen(path.c_str(), "wb");
    if (!out) throw Io_error(path, "cannot create the file");
    std::size_t done = 0;
    while (done < bytes.size()) {
      const unsigned chunk = static_cast<unsigned>(std::min<std::size_t>(bytes.size() - done, 1u << 30));
      if (gzwrite(out, bytes.data() + done, chunk) != static_cast<int>(chunk)) {
        gzclose(out);
        throw Io_error(path, "write error");
      }
      done += chunk;
    }
    if (gzclose(out) != Z_OK) throw Io_error(path, "write error");
    return;
  }
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (!out) throw Io_error(path, "cannot create the file");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  if (std::fclose(out) != 0 || !ok) throw Io_error(path, "write error");
}

/// Sequential reader of a byte buffer; every read checks the bounds and throws
/// `Io_error(path, "truncated ...")` instead of reading past the end.
class Byte_reader {
public:
  Byte_reader(const std::string& bytes, std::string path, bool big_endian)
      : bytes_(bytes), path_(std::move(path)), big_endian_(big_endian) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool at_end() const { return pos_ >= bytes_.size(); }
  void seek(std::size_t p) {
    if (p > bytes_.size()) fail_truncated(p - pos_, "data");
    pos_ = p;
  }
  /// Throws unless `count` items of `size` bytes are left (overflow-safe).
  void require(std::uint64_t count, std::uint64_t size, const char* what) const {
    if (size != 0 && count > remaining() / size) fail_truncated(count * size, what);
  }

  std::uint8_t u8(const char* what = "data") {
    require(1, 1, what);
    return static_cast<std::uint8_t>(bytes_[pos_++]);
  }
  std::uint32_t u32(const char* what = "data") {
    require(1, 4, what);
    std::uint32_t v = 0;
    const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes_.data() + pos_);
    if (big_endian_)
      v = (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
    else
      v = (std::uint32_t(p[3]) << 24) | (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[1]) << 8) | p[0];
    pos_ += 4;
    return v;
  }
  std::uint16_t u16(const char* what = "data") {
    require(1, 2, what);
    const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes_.data() + pos_);
    pos_ += 2;
    return big_endian_ ? std::uint16_t((p[0] << 8) | p[1]) : std::uint16_t((p[1] << 8) | p[0]);
  }
  std::int32_t i32(const char* what = "data") { return static_cast<std::int32_t>(u32(what)); }
  float f32(const char* what = "data") {
    const std::uint32_t u = u32(what);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::string str(std::size_t n, const char* what = "string") {
    require(n, 1, what);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  [[noreturn]] void fail(const std::string& problem) const { throw Io_error(path_, problem); }

private:
  [[noreturn]] void fail_truncated(std::uint64_t needed, const char* what) const {
    throw Io_error(path_, std::string("truncated file: the ") + what + " needs " +
                              std::to_string(needed) + " bytes at offset " + std::to_string(pos_) +
                              " but the file has " + std::to_string(bytes_.size()) + " bytes");
  }
  const std::string& bytes_;
  std::string path_;
  bool big_endian_;
  std::size_t pos_ = 0;
};

/// Appends big- or little-endian words to a byte string.
struct Byte_writer {
  std::string bytes;
  bool big_endian = true;
  void u8(std::uint8_t v) { bytes.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) {
    if (big_endian) { u8(std::uint8_t(v >> 8)); u8(std::uint8_t(v)); }
    else { u8(std::uint8_t(v)); u8(std::uint8_t(v >> 8)); }
  }
  void u32(std::uint32_t v) {
    if (big_endian)
      for (int s = 24; s >= 0; s -= 8) u8(std::uint8_t(v >> s));
    else
      for (int s = 0; s <= 24; s += 8) u8(std::uint8_t(v >> s));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
  void str(const std::string& s) { bytes += s; }
};

/// Throws unless every coordinate is finite and every face index is in [0, n).
inline void check_surface(const Surface& s, const std::string& path) {
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(s.vertices(i, c)))
        throw Io_error(path, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  const Eigen::Index n = s.vertices.rows();
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (s.faces(f, c) < 0 || s.faces(f, c) >= n)
        throw Io_error(path, "face " + std::to_string(f) + " refers to vertex " +
                                 std::to_string(s.faces(f, c)) + " but the surface has " +
                                 std::to_string(n) + " vertices");
  if (n == 0 || s.faces.rows() == 0) throw Io_error(path, "the surface has no vertices or no faces");
}

/// Applies `Per_vertex_options` to values read from `path` (what = "scalars", "labels").
template <class T>
void apply_per_vertex_options(std::vector<T>& values, const Per_vertex_options& options,
                              const std::string& path, const char* what) {
  if (options.first_values != 0) {
    if (values.size() < options.first_values)
      throw Io_error(path, "holds " + std::to_string(values.size()) + " " + what +
                               " but the first " + std::to_string(options.first_values) +
                               " were asked for");
    values.resize(options.first_values);
  }
  if (options.expected_vertices != 0 && values.size() != options.expected_vertices)
    throw Io_error(path, "holds " + std::to_string(values.size()) + " " + what +
                             " but the surface has " + std::to_string(options.expected_vertices) +
                             " vertices");
}

/// Whitespace-separated numbers of a text buffer, with the line number for messages.
class Text_tokens {
public:
  Text_tokens(const std::string& text, std::string path) : text_(text), path_(std::move(path)) {}
  /// Skips whitespace (and, when `comments` is set, from '#' to the end of the line).
  bool at_end(bool comments = false) {
    skip(comments);
    return pos_ >= text_.size();
  }
  std::size_t line() const { return line_; }
  std::string word(bool comments = false) {
    skip(comments);
    const std::size_t b = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
           !(comments && text_[pos_] == '#') && text_[pos_] != ',')
      ++pos_;
    if (pos_ < text_.size() && text_[pos_] == ',' && pos_ == b) ++pos_;
    return text_.substr(b, pos_ - b);
  }
  /// The next number; throws `Io_error` naming the line when there is none or it is malformed.
  double number(const char* what, bool comments = false) {
    if (at_end(comments))
      throw Io_error(path_, std::string("unexpected end of file: ") + what + " expected (line " +
                                std::to_string(line_) + ")");
    const std::size_t start_line = line_;
    const std::string w = word(comments);
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (w.empty() || end != w.c_str() + w.size())
      throw Io_error(path_, "line " + std::to_string(start_line) + ": \"" + w.substr(0, 40) +
                                "\" is not a number (" + what + " expected)");
    return v;
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw Io_error(path_, "line " + std::to_string(line_) + ": " + problem);
  }

private:
  void skip(bool comments) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') { ++line_; ++pos_; }
      else if (std::isspace(static_cast<unsigned char>(c)) || c == ',') ++pos_;
      else if (comments && c == '#') { while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_; }
      else break;
    }
  }
  const std::string& text_;
  std::string path_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace internal
}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
