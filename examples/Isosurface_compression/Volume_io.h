// SPDX-License-Identifier: LGPL-3.0-or-later
// Volume readers of the isocodec tool: NIfTI-1/2 (.nii, .nii.gz; 3-D and 4-D) through
// libnifti2, OpenVDB float grids (.vdb, e.g. level sets) through libopenvdb, MetaImage
// (.mhd with a data file, .mha with the data after the header; raw or zlib-compressed data,
// inflated by zlib) and raw files of given dimensions and type.
// MetaImage headers are a few "Key = Value" lines; Debian has no small library for them
// (only ITK and VTK), so they are parsed here. Every size is checked before allocation.
#ifndef ISOCODEC_VOLUME_IO_H
#define ISOCODEC_VOLUME_IO_H

#include <CGAL/Isosurface_compression/Sign_grid.h>

#include "Command_line.h"

#ifdef ISOCODEC_WITH_OPENVDB
#include <openvdb/openvdb.h>
#endif
#ifdef ISOCODEC_WITH_NIFTI
#include <nifti2_io.h>
#endif

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace isocodec {

using CGAL::Isosurface_compression::Scalar_grid;
using command_line::Bad_input;

/// How to read a headerless raw file.
struct Raw_layout {
  std::array<std::size_t, 3> dims{{0, 0, 0}};
  std::string type;  // uint8 int8 uint16 int16 uint32 int32 float32 float64
  std::array<double, 3> spacing{{1, 1, 1}};
  std::size_t offset = 0;  // bytes to skip (a header)
  bool big_endian = false;
};

inline std::size_t type_size(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {
      {"uint8", 1}, {"int8", 1}, {"uint16", 2}, {"int16", 2}, {"uint32", 4},
      {"int32", 4}, {"float32", 4}, {"float64", 8}};
  auto it = sizes.find(type);
  if (it == sizes.end())
    throw Bad_input("unknown sample type '" + type +
                    "' (uint8 int8 uint16 int16 uint32 int32 float32 float64)");
  return it->second;
}

template <class T>
float sample_as_float(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return float(v);
}

/// Converts `count` samples of `type` at `data` to floats.
inline std::vector<float> to_floats(const unsigned char* data, std::size_t count,
                                    const std::string& type, bool swap) {
  const std::size_t s = type_size(type);
  std::vector<float> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = data + i * s;
    if (type == "uint8") out[i] = sample_as_float<std::uint8_t>(p, swap);
    else if (type == "int8") out[i] = sample_as_float<std::int8_t>(p, swap);
    else if (type == "uint16") out[i] = sample_as_float<std::uint16_t>(p, swap);
    else if (type == "int16") out[i] = sample_as_float<std::int16_t>(p, swap);
    else if (type == "uint32") out[i] = sample_as_float<std::uint32_t>(p, swap);
    else if (type == "int32") out[i] = sample_as_float<std::int32_t>(p, swap);
    else if (type == "float32") out[i] = sample_as_float<float>(p, swap);
    else out[i] = sample_as_float<double>(p, swap);
  }
  return out;
}

inline void check_dims(const std::array<std::size_t, 3>& d, std::size_t frames,
                       const std::string& file) {
  const std::size_t limit = (std::size_t(1) << CGAL::Isosurface_compression::max_grid_exponent) - 1;
  for (std::size_t x : d)
    if (x == 0 || x > limit)
      throw Bad_input(file + ": volume dimensions " + std::to_string(d[0]) + "x" +
                      std::to_string(d[1]) + "x" + std::to_string(d[2]) +
                      " outside 1.." + std::to_string(limit));
  if (frames == 0 || frames > 10000) throw Bad_input(file + ": bad frame count");
}

/// Splits `count` frames of dims from `values` (frame-major).
inline std::vector<Scalar_grid> split_frames(std::vector<float> values,
                                             const std::array<std::size_t, 3>& dims,
                                             const std::array<double, 3>& spacing,
                                             std::size_t frames) {
  std::vector<Scalar_grid> out(frames);
  const std::size_t n = dims[0] * dims[1] * dims[2];
  for (std::size_t t = 0; t < frames; ++t) {
    out[t].dims = dims;
    out[t].spacing = spacing;
    out[t].values.assign(values.begin() + std::ptrdiff_t(t * n),
                         values.begin() + std::ptrdiff_t((t + 1) * n));
  }
  return out;
}

/// The volumes of `layout` held by `bytes`, their raw samples.
inline std::vector<Scalar_grid> decode_samples(const std::vector<unsigned char>& bytes,
                                               const Raw_layout& layout, std::size_t frames) {
  return split_frames(to_floats(bytes.data(), bytes.size() / type_size(layout.type), layout.type,
                                layout.big_endian),
                      layout.dims, layout.spacing, frames);
}

/// Reads a raw file holding `frames` volumes of `layout`.
inline std::vector<Scalar_grid> read_raw(const std::string& file, const Raw_layout& layout,
                                         std::size_t frames = 0) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw Bad_input(file + ": cannot open");
  const std::size_t size = std::size_t(in.tellg());
  const std::size_t s = type_size(layout.type);
  check_dims(layout.dims, 1, file);
  const std::size_t frame_bytes = layout.dims[0] * layout.dims[1] * layout.dims[2] * s;
  if (size < layout.offset + frame_bytes)
    throw Bad_input(file + ": " + std::to_string(size) + " bytes, too small for a " +
                    std::to_string(layout.dims[0]) + "x" + std::to_string(layout.dims[1]) + "x" +
                    std::to_string(layout.dims[2]) + " " + layout.type + " volume");
  if (frames == 0) frames = (size - layout.offset) / frame_bytes;
  if ((size - layout.offset) != frames * frame_bytes)
    throw Bad_input(file + ": size is not a whole number of " + std::to_string(frame_bytes) +
                    "-byte frames after the " + std::to_string(layout.offset) + "-byte offset");
  check_dims(layout.dims, frames, file);
  std::vector<unsigned char> bytes(frames * frame_bytes);
  in.seekg(std::streamoff(layout.offset));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!in) throw Bad_input(file + ": read error");
  return decode_samples(bytes, layout, frames);
}

/// The bytes of `file` from `offset` to its end.
inline std::vector<unsigned char> read_tail(const std::string& file, std::size_t offset) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw Bad_input(file + ": cannot open");
  const std::size_t size = std::size_t(in.tellg());
  if (size < offset) throw Bad_input(file + ": ends before its data");
  std::vector<unsigned char> bytes(size - offset);
  in.seekg(std::streamoff(offset));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!in) throw Bad_input(file + ": read error");
  return bytes;
}

/// Inflates zlib (as MetaImage writers use) or gzip data that must expand to exactly
/// `expected` bytes; `file` names the data in messages.
inline std::vector<unsigned char> inflate_exactly(const std::vector<unsigned char>& packed,
                                                  std::size_t expected, const std::string& file) {
  // Deflate expands at most 1032:1 (258 bytes per 2-bit code), so a header claiming more
  // cannot be right and is rejected before allocating.
  constexpr std::size_t max_deflate_ratio = 1032;
  if (expected / max_deflate_ratio > packed.size())
    throw Bad_input(file + ": " + std::to_string(packed.size()) +
                    " bytes of compressed data cannot expand to the " + std::to_string(expected) +
                    " bytes of DimSize x element size");
  std::vector<unsigned char> out(expected + 1);  // one byte more detects longer data
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK)  // 15 + 32: a zlib or a gzip header
    throw Bad_input(file + ": cannot start zlib");
  constexpr std::size_t chunk = UINT_MAX;  // zlib counts bytes in unsigned int
  std::size_t consumed = 0, produced = 0;
  int status = Z_OK;
  do {
    z.next_in = const_cast<unsigned char*>(packed.data()) + consumed;
    z.avail_in = uInt(std::min(packed.size() - consumed, chunk));
    z.next_out = out.data() + produced;
    z.avail_out = uInt(std::min(out.size() - produced, chunk));
    const uInt available_in = z.avail_in, available_out = z.avail_out;
    status = inflate(&z, Z_NO_FLUSH);
    consumed += available_in - z.avail_in;
    produced += available_out - z.avail_out;
  } while (status == Z_OK && produced < out.size());
  const std::string reason = z.msg ? z.msg : "";
  inflateEnd(&z);
  if (produced > expected)
    throw Bad_input(file + ": the compressed data expands to more than the " +
                    std::to_string(expected) + " bytes of DimSize x element size");
  if (status == Z_DATA_ERROR || status == Z_NEED_DICT)
    throw Bad_input(file + ": corrupt compressed data (zlib: " + reason + ")");
  if (status == Z_MEM_ERROR) throw Bad_input(file + ": out of memory while inflating");
  if (status != Z_STREAM_END)
    throw Bad_input(file + ": the compressed data is truncated (" + std::to_string(produced) +
                    " of " + std::to_string(expected) + " bytes inflated)");
  if (produced != expected)
    throw Bad_input(file + ": the compressed data expands to " + std::to_string(produced) +
                    " bytes, DimSize x element size is " + std::to_string(expected));
  out.resize(expected);
  return out;
}

/// What a MetaImage header says: the layout of the samples (`layout.offset` is where the data
/// starts when they follow the header), the frame count, where the data is and how it is packed.
struct Metaimage_header {
  Raw_layout layout;
  std::size_t frames = 1;
  std::string data_file;  // "LOCAL" or the path as written
  bool compressed = false;
  bool has_compressed_size = false;
  std::size_t compressed_size = 0;
};

/// A whole non-negative decimal count, or nullopt.
inline std::optional<std::size_t> parse_count(const std::string& text) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

/// Parses the "Key = Value" lines of a MetaImage header from `in` up to ElementDataFile (the
/// last key; LOCAL data starts on the next byte). Throws Bad_input naming `file` and the line
/// on a repeated key, a missing or malformed NDims, DimSize, ElementType, ElementSpacing or
/// CompressedDataSize, and on dimensions outside the codec's grid.
inline Metaimage_header parse_metaimage_header(std::istream& in, const std::string& file) {
  auto trim = [](const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  std::map<std::string, std::string> keys;
  std::string line;
  bool ended = false;
  for (std::size_t number = 1; !ended && std::getline(in, line); ++number) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq));
    if (!keys.emplace(key, trim(line.substr(eq + 1))).second)
      throw Bad_input(file + ": line " + std::to_string(number) + ": MetaImage key " + key + " given twice");
    ended = key == "ElementDataFile";
  }
  if (!ended) throw Bad_input(file + ": MetaImage header lacks ElementDataFile (not a MetaImage header?)");
  auto need = [&](const std::string& k) {
    auto it = keys.find(k);
    if (it == keys.end()) throw Bad_input(file + ": MetaImage header lacks " + k);
    return it->second;
  };
  Metaimage_header h;
  const std::string ndims = need("NDims");
  if (ndims != "3" && ndims != "4") throw Bad_input(file + ": NDims must be 3 or 4, got '" + ndims + "'");
  std::istringstream ds(need("DimSize"));
  std::array<std::size_t, 4> d{{0, 0, 0, 1}};
  for (int i = 0; i < ndims[0] - '0'; ++i) {
    std::string word;
    const std::optional<std::size_t> n = (ds >> word) ? parse_count(word) : std::nullopt;
    if (!n) throw Bad_input(file + ": DimSize needs " + ndims + " whole numbers, got '" + keys["DimSize"] + "'");
    d[std::size_t(i)] = *n;
  }
  if (!(ds >> std::ws).eof()) throw Bad_input(file + ": DimSize has more than NDims = " + ndims + " values");
  static const std::map<std::string, std::string> types = {
      {"MET_UCHAR", "uint8"}, {"MET_CHAR", "int8"}, {"MET_USHORT", "uint16"},
      {"MET_SHORT", "int16"}, {"MET_UINT", "uint32"}, {"MET_INT", "int32"},
      {"MET_FLOAT", "float32"}, {"MET_DOUBLE", "float64"}};
  auto t = types.find(need("ElementType"));
  if (t == types.end()) throw Bad_input(file + ": unsupported ElementType " + need("ElementType"));
  h.layout.dims = {{d[0], d[1], d[2]}};
  h.layout.type = t->second;
  h.frames = d[3];
  check_dims(h.layout.dims, h.frames, file);
  if (keys.count("ElementSpacing")) {
    std::istringstream ss(keys["ElementSpacing"]);
    for (auto& s : h.layout.spacing)
      if (!(ss >> s) || !(s > 0) || !std::isfinite(s)) throw Bad_input(file + ": bad ElementSpacing");
  }
  for (const char* k : {"ElementByteOrderMSB", "BinaryDataByteOrderMSB"})
    if (keys.count(k) && keys[k] == "True") h.layout.big_endian = true;
  h.data_file = need("ElementDataFile");
  if (h.data_file.empty()) throw Bad_input(file + ": empty ElementDataFile");
  h.compressed = keys.count("CompressedData") && keys["CompressedData"] == "True";
  if (h.compressed && keys.count("CompressedDataSize")) {
    const std::optional<std::size_t> n = parse_count(keys["CompressedDataSize"]);
    if (!n) throw Bad_input(file + ": bad CompressedDataSize '" + keys["CompressedDataSize"] + "'");
    h.has_compressed_size = true;
    h.compressed_size = *n;
  }
  if (h.data_file == "LOCAL") {
    const std::streamoff offset = in.tellg();
    h.layout.offset = offset < 0 ? 0 : std::size_t(offset);
  }
  return h;
}

/// The volumes of `header` from its compressed data `packed` (named `data` in messages).
inline std::vector<Scalar_grid> decode_compressed_metaimage(const Metaimage_header& header,
                                                            const std::vector<unsigned char>& packed,
                                                            const std::string& data) {
  if (header.has_compressed_size && header.compressed_size != packed.size())
    throw Bad_input(data + ": CompressedDataSize is " + std::to_string(header.compressed_size) + " but " + data +
                    " holds " + std::to_string(packed.size()) +
                    " bytes of compressed data (truncated or a wrong header)");
  const Raw_layout& l = header.layout;
  const std::size_t expected = header.frames * l.dims[0] * l.dims[1] * l.dims[2] * type_size(l.type);
  return decode_samples(inflate_exactly(packed, expected, data), l, header.frames);
}

/// Reads a MetaImage volume, 3-D or 4-D: a header (.mhd) naming its data file, or a header
/// followed by its data (.mha, or any header with ElementDataFile = LOCAL); the data raw or,
/// with CompressedData = True, zlib-compressed (its CompressedDataSize checked when given).
inline std::vector<Scalar_grid> read_metaimage(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Bad_input(file + ": cannot open");
  Metaimage_header header = parse_metaimage_header(in, file);
  std::string data = header.data_file;
  if (data == "LOCAL") {  // the data follows the header line
    data = file;
  } else {
    header.layout.offset = 0;
    const auto slash = file.find_last_of('/');
    if (slash != std::string::npos && data.front() != '/') data = file.substr(0, slash + 1) + data;
    if (!std::ifstream(data, std::ios::binary))
      throw Bad_input(file + ": cannot open its data file " + data);
  }
  if (!header.compressed) return read_raw(data, header.layout, header.frames);
  return decode_compressed_metaimage(header, read_tail(data, header.layout.offset), data);
}

#ifdef ISOCODEC_WITH_NIFTI
/// Reads a NIfTI-1 or NIfTI-2 volume (3-D, or 4-D = one volume per time point).
inline std::vector<Scalar_grid> read_nifti(const std::string& file) {
  nifti_set_debug_level(0);
  nifti_image* header = nifti_image_read(file.c_str(), 0);
  if (!header) throw Bad_input(file + ": not a readable NIfTI file");
  const std::array<std::size_t, 3> dims{{std::size_t(std::max<int64_t>(header->nx, 0)),
                                         std::size_t(std::max<int64_t>(header->ny, 0)),
                                         std::size_t(std::max<int64_t>(header->nz, 0))}};
  const std::size_t frames = std::size_t(std::max<int64_t>(header->nt, 1));
  const bool higher = header->nu > 1 || header->nv > 1 || header->nw > 1;
  nifti_image_free(header);
  if (higher) throw Bad_input(file + ": more than 4 dimensions");
  check_dims(dims, frames, file);
  nifti_image* nim = nifti_image_read(file.c_str(), 1);
  if (!nim || !nim->data) {
    if (nim) nifti_image_free(nim);
    throw Bad_input(file + ": cannot read the NIfTI data (truncated?)");
  }
  static const std::map<int, std::string> types = {
      {DT_UINT8, "uint8"}, {DT_INT8, "int8"}, {DT_UINT16, "uint16"}, {DT_INT16, "int16"},
      {DT_UINT32, "uint32"}, {DT_INT32, "int32"}, {DT_FLOAT32, "float32"}, {DT_FLOAT64, "float64"}};
  auto t = types.find(nim->datatype);
  if (t == types.end()) {
    const int dt = nim->datatype;
    nifti_image_free(nim);
    throw Bad_input(file + ": unsupported NIfTI datatype " + std::to_string(dt));
  }
  std::vector<float> values = to_floats(static_cast<const unsigned char*>(nim->data),
                                        dims[0] * dims[1] * dims[2] * frames, t->second, false);
  if (nim->scl_slope != 0 && std::isfinite(nim->scl_slope) &&
      (nim->scl_slope != 1 || nim->scl_inter != 0))
    for (float& v : values) v = float(v * nim->scl_slope + nim->scl_inter);
  std::array<double, 3> spacing{{nim->dx, nim->dy, nim->dz}};
  for (double& s : spacing)
    if (!(s > 0) || !std::isfinite(s)) s = 1;
  nifti_image_free(nim);
  return split_frames(std::move(values), dims, spacing, frames);
}
#endif

#ifdef ISOCODEC_WITH_OPENVDB
/// Reads the first float grid of each .vdb file, densely, on the union of their active
/// bounding boxes grown by one voxel (so that a narrow band closes); voxels off the band take
/// the grid's value there (the background with the level set's sign).
inline std::vector<Scalar_grid> read_openvdb(const std::vector<std::string>& files) {
  openvdb::initialize();
  std::vector<openvdb::FloatGrid::Ptr> grids;
  openvdb::CoordBBox box;
  for (const std::string& file : files) {
    openvdb::FloatGrid::Ptr grid;
    try {
      openvdb::io::File f(file);
      f.open();
      const openvdb::GridPtrVecPtr all = f.getGrids();  // keeps the grids alive
      for (const auto& g : *all)
        if ((grid = openvdb::gridPtrCast<openvdb::FloatGrid>(g))) break;
    } catch (const openvdb::Exception& e) {
      throw Bad_input(file + ": not a readable OpenVDB file (" + e.what() + ")");
    }
    if (!grid) throw Bad_input(file + ": holds no float grid");
    const openvdb::CoordBBox b = grid->evalActiveVoxelBoundingBox();
    if (b.empty()) throw Bad_input(file + ": the grid has no active voxel");
    box.expand(b);
    grids.push_back(grid);
  }
  box.expand(1);
  const openvdb::Coord d = box.dim();
  const std::array<std::size_t, 3> dims{{std::size_t(d.x()), std::size_t(d.y()), std::size_t(d.z())}};
  check_dims(dims, grids.size(), files.front());
  std::vector<Scalar_grid> out(grids.size());
  for (std::size_t t = 0; t < grids.size(); ++t) {
    const openvdb::Vec3d voxel = grids[t]->voxelSize();
    out[t].dims = dims;
    out[t].spacing = {{voxel.x(), voxel.y(), voxel.z()}};
    out[t].values.resize(dims[0] * dims[1] * dims[2]);
    auto accessor = grids[t]->getConstAccessor();
    std::size_t i = 0;
    for (int z = box.min().z(); z <= box.max().z(); ++z)
      for (int y = box.min().y(); y <= box.max().y(); ++y)
        for (int x = box.min().x(); x <= box.max().x(); ++x)
          out[t].values[i++] = accessor.getValue(openvdb::Coord(x, y, z));
  }
  return out;
}
#endif

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Reads a volume file by its extension; `raw` describes .raw/.bin/other files.
inline std::vector<Scalar_grid> read_volume(const std::string& file, const Raw_layout& raw) {
  if (ends_with(file, ".nii") || ends_with(file, ".nii.gz")) {
#ifdef ISOCODEC_WITH_NIFTI
    return read_nifti(file);
#else
    throw Bad_input(file + ": this build reads no NIfTI (libnifti2-dev was missing)");
#endif
  }
  if (ends_with(file, ".mhd") || ends_with(file, ".mha")) return read_metaimage(file);
  if (ends_with(file, ".vdb")) {
#ifdef ISOCODEC_WITH_OPENVDB
    return read_openvdb({file});
#else
    throw Bad_input(file + ": this build reads no OpenVDB (libopenvdb-dev was missing)");
#endif
  }
  if (raw.type.empty())
    throw Bad_input(file + ": unknown volume format (.nii, .nii.gz, .mhd, .mha, .vdb, or raw with "
                           "--raw-dims and --raw-type)");
  return read_raw(file, raw);
}

}  // namespace isocodec

#endif
