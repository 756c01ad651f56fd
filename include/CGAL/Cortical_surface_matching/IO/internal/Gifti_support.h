// SPDX-License-Identifier: LGPL-3.0-or-later
// Machinery of gifti_io.h: the check of a GIfTI file's XML and data sizes before libgiftiio
// reads it, temporary files for compressed GIfTI, and conversion of libgiftiio's arrays.
#ifndef CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_GIFTI_SUPPORT_H
#define CGAL_CORTICAL_SURFACE_MATCHING_IO_INTERNAL_GIFTI_SUPPORT_H

#include <CGAL/Cortical_surface_matching/IO/Cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/internal/File_bytes.h>

#include <expat.h>
#include <nifti1_io.h>
#include <zlib.h>
extern "C" {  // libgiftiio's header has no C++ linkage guard
#include <gifti_io.h>
}

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Cortical_surface_matching {
namespace IO {

namespace internal {

/// A temporary file removed when this object dies (libgiftiio reads and writes named files
/// only, so gzip-compressed GIfTI goes through one).
class Temporary_file {
public:
  explicit Temporary_file(const std::string& suffix) {
    static std::atomic<unsigned> counter{0};
    const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = (std::filesystem::temp_directory_path() /
             ("cortical_io_" + std::to_string(tick) + "_" + std::to_string(counter++) + suffix))
                .string();
  }
  ~Temporary_file() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  Temporary_file(const Temporary_file&) = delete;
  Temporary_file& operator=(const Temporary_file&) = delete;
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

/// Sets libgiftiio's verbosity to 0 for the lifetime of this object.
class Quiet_gifti {
public:
  Quiet_gifti() : old_(gifti_get_verb()) { gifti_set_verb(0); }
  ~Quiet_gifti() { gifti_set_verb(old_); }

private:
  int old_;
};

struct Gifti_image {
  gifti_image* image = nullptr;
  ~Gifti_image() {
    if (image) gifti_free_image(image);
  }
};

inline bool is_gifti(const std::string& bytes) {
  std::size_t p = 0;
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF) p = 3;  // UTF-8 BOM
  while (p < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[p]))) ++p;
  return bytes.compare(p, 5, "<?xml") == 0 || bytes.compare(p, 6, "<GIFTI") == 0;
}

/// Checks, with expat (which libgiftiio uses too), that the XML is well formed and that every
/// DataArray's data has exactly the size its Dimensionality, Dim0..Dim5 and DataType declare
/// (ASCII: the number of values; Base64Binary and GZipBase64Binary: the decoded and inflated
/// bytes). libgiftiio warns on stderr about a size mismatch and keeps going with a partly
/// filled array, and prints parse errors whatever its verbosity: so the file is refused here
/// first, with a precise message, and libgiftiio only ever sees consistent files.
class Gifti_validator {
public:
  Gifti_validator(std::string path) : path_(std::move(path)) {}

  void run(const std::string& bytes) {
    XML_Parser parser = XML_ParserCreate(nullptr);
    if (!parser) throw Io_error(path_, "cannot create an XML parser");
    parser_ = parser;
    XML_SetUserData(parser, this);
    XML_SetElementHandler(parser, &Gifti_validator::start, &Gifti_validator::end);
    XML_SetCharacterDataHandler(parser, &Gifti_validator::text);
    const bool ok = bytes.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()) &&
                    XML_Parse(parser, bytes.data(), static_cast<int>(bytes.size()), 1) == XML_STATUS_OK;
    const std::string message = ok ? "" : XML_ErrorString(XML_GetErrorCode(parser));
    const unsigned long line = ok ? 0 : static_cast<unsigned long>(XML_GetCurrentLineNumber(parser));
    XML_ParserFree(parser);
    if (!error_.empty()) throw Io_error(path_, error_);
    if (!ok)
      throw Io_error(path_, "cannot be read as GIfTI: malformed XML (" + message + " at line " +
                                std::to_string(line) + ")");
  }

private:
  static void start(void* self, const XML_Char* name, const XML_Char** attributes) {
    auto* v = static_cast<Gifti_validator*>(self);
    const std::string element = name;
    if (element == "DataArray") {
      v->array_ = {};
      ++v->arrays_;
      for (int k = 0; attributes[k]; k += 2) v->array_.attributes[attributes[k]] = attributes[k + 1];
    } else if (element == "Data") {
      v->in_data_ = true;
      v->data_.clear();
    }
  }
  static void text(void* self, const XML_Char* s, int length) {
    auto* v = static_cast<Gifti_validator*>(self);
    if (v->in_data_) v->data_.append(s, static_cast<std::size_t>(length));
  }
  static void end(void* self, const XML_Char* name) {
    auto* v = static_cast<Gifti_validator*>(self);
    if (std::string(name) != "Data" || !v->in_data_) return;
    v->in_data_ = false;
    v->check_array();
    if (!v->error_.empty()) XML_StopParser(v->parser_, XML_FALSE);
  }

  std::string attribute(const char* key) const {
    auto it = array_.attributes.find(key);
    return it == array_.attributes.end() ? std::string() : it->second;
  }
  void fail(const std::string& problem) {
    if (error_.empty()) error_ = "GIfTI data array " + std::to_string(arrays_ - 1) + ": " + problem;
  }

  void check_array() {
    char* end = nullptr;
    const std::string dimensionality = attribute("Dimensionality");
    const long k = std::strtol(dimensionality.c_str(), &end, 10);
    if (dimensionality.empty() || *end || k < 1 || k > 6) return fail("invalid Dimensionality \"" + dimensionality + "\"");
    unsigned long long values = 1;
    for (long d = 0; d < k; ++d) {
      const std::string text = attribute(("Dim" + std::to_string(d)).c_str());
      const long long n = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end || n < 1) return fail("invalid Dim" + std::to_string(d) + " \"" + text + "\"");
      values *= static_cast<unsigned long long>(n);
      if (values > (1ull << 31)) return fail("more than 2^31 values");
    }
    static const std::map<std::string, int> sizes = {
        {"NIFTI_TYPE_FLOAT32", 4}, {"NIFTI_TYPE_FLOAT64", 8}, {"NIFTI_TYPE_INT32", 4},
        {"NIFTI_TYPE_UINT32", 4},  {"NIFTI_TYPE_INT16", 2},   {"NIFTI_TYPE_UINT16", 2},
        {"NIFTI_TYPE_INT8", 1},    {"NIFTI_TYPE_UINT8", 1},   {"NIFTI_TYPE_INT64", 8}};
    const auto size = sizes.find(attribute("DataType"));
    if (size == sizes.end()) return fail("unsupported DataType \"" + attribute("DataType") + "\"");
    const unsigned long long bytes = values * static_cast<unsigned long long>(size->second);
    const std::string encoding = attribute("Encoding");
    if (encoding == "ASCII") {
      unsigned long long tokens = 0;
      bool in_token = false;
      for (char c : data_) {
        const bool space = std::isspace(static_cast<unsigned char>(c));
        if (!space && !in_token) ++tokens;
        in_token = !space;
      }
      if (tokens != values)
        fail("holds " + std::to_string(tokens) + " values but its dimensions declare " + std::to_string(values));
    } else if (encoding == "Base64Binary" || encoding == "GZipBase64Binary") {
      std::string decoded;
      if (!decode_base64(decoded)) return fail("invalid base64 data");
      unsigned long long got = decoded.size();
      if (encoding == "GZipBase64Binary" && !inflated_size(decoded, bytes, got))
        return fail("corrupt compressed data");
      if (got != bytes)
        fail(std::string(got > bytes ? "holds more than " : "holds ") + std::to_string(got > bytes ? bytes : got) +
             " bytes of data but its dimensions and DataType declare " + std::to_string(bytes));
    } else if (encoding == "ExternalFileBinary") {
      fail("data in an external file (ExternalFileBinary) is not supported");
    } else {
      fail("unknown Encoding \"" + encoding + "\"");
    }
  }

  bool decode_base64(std::string& out) const {
    unsigned buffer = 0;
    int bits = 0;
    bool padding = false;
    out.reserve(data_.size() * 3 / 4);
    for (char c : data_) {
      int value;
      if (c >= 'A' && c <= 'Z') value = c - 'A';
      else if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
      else if (c >= '0' && c <= '9') value = c - '0' + 52;
      else if (c == '+') value = 62;
      else if (c == '/') value = 63;
      else if (c == '=') { padding = true; continue; }
      else if (std::isspace(static_cast<unsigned char>(c))) continue;
      else return false;
      if (padding) return false;  // data after the padding
      buffer = (buffer << 6) | static_cast<unsigned>(value);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<char>((buffer >> bits) & 0xFF));
      }
    }
    return true;
  }

  /// Inflates zlib or gzip data, counting the bytes (stops past `limit` + 1).
  static bool inflated_size(const std::string& in, unsigned long long limit, unsigned long long& size) {
    z_stream z{};
    if (inflateInit2(&z, 15 + 32) != Z_OK) return false;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    z.avail_in = static_cast<uInt>(in.size());
    std::vector<unsigned char> scratch(1 << 16);
    size = 0;
    int rc = Z_OK;
    while (rc == Z_OK && size <= limit) {
      z.next_out = scratch.data();
      z.avail_out = static_cast<uInt>(scratch.size());
      rc = inflate(&z, Z_NO_FLUSH);
      size += scratch.size() - z.avail_out;
      if (rc == Z_BUF_ERROR && z.avail_in == 0) break;
    }
    inflateEnd(&z);
    return rc == Z_STREAM_END || size > limit;
  }

  struct Array {
    std::map<std::string, std::string> attributes;
  };
  std::string path_;
  XML_Parser parser_ = nullptr;
  Array array_;
  int arrays_ = 0;
  bool in_data_ = false;
  std::string data_;
  std::string error_;
};

inline void validate_gifti_xml(const std::string& bytes, const std::string& path) {
  Gifti_validator(path).run(bytes);
}

/// Reads the GIfTI file `path` (gzip-compressed or not) into `holder`.
inline void read_gifti(const std::string& path, Gifti_image& holder) {
  const std::string bytes = read_file_bytes(path);
  if (!is_gifti(bytes)) throw Io_error(path, "not a GIfTI file (no XML header)");
  validate_gifti_xml(bytes, path);
  Quiet_gifti quiet;
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  unsigned char head[2] = {0, 0};
  const bool compressed =
      probe && std::fread(head, 1, 2, probe) == 2 && head[0] == 0x1f && head[1] == 0x8b;
  if (probe) std::fclose(probe);
  if (compressed) {
    Temporary_file plain(".gii");
    write_file_bytes(plain.path(), bytes);
    holder.image = gifti_read_image(plain.path().c_str(), 1);
  } else {
    holder.image = gifti_read_image(path.c_str(), 1);
  }
  if (!holder.image)
    throw Io_error(path, "cannot be read as GIfTI (malformed XML, unsupported encoding or corrupt data)");
  if (holder.image->numDA <= 0 || !holder.image->darray)
    throw Io_error(path, "the GIfTI file has no data arrays");
}

/// Value k of a data array as a double, for every GIfTI data type.
inline double gifti_value(const giiDataArray* da, long long k) {
  const void* d = da->data;
  switch (da->datatype) {
    case NIFTI_TYPE_FLOAT32: return static_cast<const float*>(d)[k];
    case NIFTI_TYPE_FLOAT64: return static_cast<const double*>(d)[k];
    case NIFTI_TYPE_INT32: return static_cast<const std::int32_t*>(d)[k];
    case NIFTI_TYPE_UINT32: return static_cast<const std::uint32_t*>(d)[k];
    case NIFTI_TYPE_INT16: return static_cast<const std::int16_t*>(d)[k];
    case NIFTI_TYPE_UINT16: return static_cast<const std::uint16_t*>(d)[k];
    case NIFTI_TYPE_INT8: return static_cast<const std::int8_t*>(d)[k];
    case NIFTI_TYPE_UINT8: return static_cast<const std::uint8_t*>(d)[k];
    case NIFTI_TYPE_INT64: return static_cast<double>(static_cast<const std::int64_t*>(d)[k]);
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/// The rows x cols values of a data array (row-major), whatever its index order.
inline std::vector<double> gifti_matrix(const giiDataArray* da, const std::string& path,
                                        long long cols_expected, long long& rows) {
  long long r = 0, c = 0;
  if (!da->data || gifti_DA_rows_cols(const_cast<giiDataArray*>(da), &r, &c) != 0)
    throw Io_error(path, "a GIfTI data array has no data or invalid dimensions");
  if (da->num_dim == 1) c = 1;
  if (cols_expected > 0 && c != cols_expected)
    throw Io_error(path, "a GIfTI " + std::string(gifti_intent_to_string(da->intent)) + " array has " +
                             std::to_string(c) + " columns, " + std::to_string(cols_expected) + " expected");
  std::vector<double> out(static_cast<std::size_t>(r * c));
  const bool column_major = da->ind_ord == GIFTI_IND_ORD_COL_MAJOR && c > 1;
  for (long long i = 0; i < r; ++i)
    for (long long j = 0; j < c; ++j) {
      const double v = gifti_value(da, column_major ? j * r + i : i * c + j);
      if (std::isnan(v) && da->datatype != NIFTI_TYPE_FLOAT32 && da->datatype != NIFTI_TYPE_FLOAT64)
        throw Io_error(path, "unsupported GIfTI data type " + std::string(gifti_datatype2str(da->datatype)));
      out[static_cast<std::size_t>(i * c + j)] = v;
    }
  rows = r;
  return out;
}

inline giiDataArray* find_array(gifti_image* g, int intent) {
  for (int i = 0; i < g->numDA; ++i)
    if (g->darray[i] && g->darray[i]->intent == intent) return g->darray[i];
  return nullptr;
}

/// Appends a row-major data array of `rows` x `cols` values of `datatype`; returns it.
inline giiDataArray* add_array(gifti_image* g, int intent, int datatype, long long rows, int cols,
                               const std::string& path) {
  if (gifti_add_empty_darray(g, 1) != 0) throw Io_error(path, "libgiftiio cannot add a data array");
  giiDataArray* da = g->darray[g->numDA - 1];
  da->intent = intent;
  da->datatype = datatype;
  da->ind_ord = GIFTI_IND_ORD_ROW_MAJOR;
  da->num_dim = cols > 1 ? 2 : 1;
  da->dims[0] = static_cast<int>(rows);
  da->dims[1] = cols > 1 ? cols : 0;
  da->encoding = GIFTI_ENCODING_B64GZ;
  da->endian = gifti_get_this_endian();
  int nbyper = 0, swapsize = 0;
  gifti_datatype_sizes(datatype, &nbyper, &swapsize);
  da->nbyper = nbyper;
  da->nvals = gifti_darray_nvals(da);
  const int index = g->numDA - 1;
  if (gifti_alloc_DA_data(g, &index, 1) != 0 || !da->data)
    throw Io_error(path, "libgiftiio cannot allocate a data array");
  return da;
}

inline void write_gifti(const std::string& path, gifti_image* g) {
  Quiet_gifti quiet;
  if (ends_with(path, ".gz")) {
    Temporary_file plain(".gii");
    if (gifti_write_image(g, plain.path().c_str(), 1) != 0)
      throw Io_error(path, "libgiftiio cannot write the file");
    write_file_bytes(path, read_file_bytes(plain.path()));
  } else if (gifti_write_image(g, path.c_str(), 1) != 0) {
    throw Io_error(path, "libgiftiio cannot write the file (directory missing or unwritable?)");
  }
}

inline void add_structure(gifti_image* g, giiDataArray* da, const std::string& structure) {
  if (structure.empty()) return;
  gifti_add_to_meta(&da->meta, "AnatomicalStructurePrimary", structure.c_str(), 1);
  gifti_add_to_meta(&g->meta, "AnatomicalStructurePrimary", structure.c_str(), 1);
}

inline const giiDataArray* per_vertex_array(gifti_image* g, int which, const std::string& path) {
  int k = 0;
  for (int i = 0; i < g->numDA; ++i) {
    const giiDataArray* da = g->darray[i];
    if (!da || da->intent == NIFTI_INTENT_POINTSET || da->intent == NIFTI_INTENT_TRIANGLE) continue;
    if (k++ == which) return da;
  }
  throw Io_error(path, "the GIfTI file has no per-vertex data array number " + std::to_string(which) +
                           " (it holds " + std::to_string(k) + ")");
}

}  // namespace internal

}  // namespace IO
}  // namespace Cortical_surface_matching
}  // namespace CGAL

#endif
