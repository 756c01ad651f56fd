// SPDX-License-Identifier: LGPL-3.0-or-later
// isocodec: dual-contouring extraction and progressive static coding of isosurfaces.
#include <CGAL/Isosurface_compression/Codec.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include "Command_line.h"
#include "Volume_io.h"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace ic = CGAL::Isosurface_compression;
using command_line::Arguments;
using command_line::Bad_input;
using command_line::Failure;
using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;

namespace {

const char* synopsis =
    "extract VOLUME --isovalue A -o MESH\n"
    "       isocodec encode VOLUME... [--isovalue A | --isovalues A1,A2,...] [--step D | --bits B]"
    " -o STREAM [--report R.json]\n"
    "       isocodec decode STREAM -o PATTERN [--level L]\n"
    "       isocodec info STREAM";

const char* description =
    "Progressive octree coding of isosurfaces (sign-grid octree, dual contouring, context-based\n"
    "arithmetic coding, local-frame geometry). VOLUME: .nii/.nii.gz (3-D or 4-D: one frame per\n"
    "time point), .vdb (OpenVDB float grid, e.g. a level set: inside below by default), .mhd\n"
    "(MetaImage), or a raw file with --raw-dims and --raw-type. Several\n"
    "volumes, a 4-D volume or a list of isovalues make a sequence of frames, each coded\n"
    "statically. MESH and PATTERN: .off, .obj, .ply or .stl; PATTERN may hold one %d-style\n"
    "field (e.g. frame_%03d.off) replaced by the frame number. Coordinates: voxel index times\n"
    "spacing. Steps are in voxels.";

std::vector<double> parse_list(const Arguments& a, const std::string& s, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(a.to_double(item, what));
  if (out.empty()) throw Bad_input("isocodec: " + what + " is empty");
  return out;
}

isocodec::Raw_layout raw_layout(const Arguments& a) {
  isocodec::Raw_layout r;
  if (!a.has("raw-dims")) return r;
  const auto d = parse_list(a, a.get("raw-dims"), "--raw-dims");
  if (d.size() != 3) throw Bad_input("isocodec: --raw-dims expects NX,NY,NZ");
  for (int k = 0; k < 3; ++k) {
    if (!(d[k] >= 1 && d[k] <= 1e6 && d[k] == std::floor(d[k])))
      throw Bad_input("isocodec: --raw-dims expects positive integers");
    r.dims[k] = std::size_t(d[k]);
  }
  r.type = a.get("raw-type", "uint8");
  isocodec::type_size(r.type);
  if (a.has("raw-spacing")) {
    const auto s = parse_list(a, a.get("raw-spacing"), "--raw-spacing");
    if (s.size() != 3 || !(s[0] > 0 && s[1] > 0 && s[2] > 0))
      throw Bad_input("isocodec: --raw-spacing expects three positive numbers");
    r.spacing = {{s[0], s[1], s[2]}};
  }
  const long offset = a.get_int("raw-offset", 0);
  if (offset < 0) throw Bad_input("isocodec: --raw-offset must be >= 0");
  r.offset = std::size_t(offset);
  r.big_endian = a.has("raw-big-endian");
  return r;
}

// Level sets (.vdb) are negative inside: their default is "below".
ic::Inside inside_of(const Arguments& a) {
  const auto& p = a.positional();
  const bool level_set = p.size() > 1 && isocodec::ends_with(p[1], ".vdb");
  const std::string s = a.get("inside", level_set ? "below" : "above");
  if (s == "above") return ic::Inside::above;
  if (s == "below") return ic::Inside::below;
  throw Bad_input("isocodec: --inside expects 'above' or 'below'");
}

// Frames: every volume of every file, paired with the isovalues.
struct Frames {
  std::vector<ic::Scalar_grid> volumes;
  std::vector<ic::Volume_frame> frames;
};

Frames load_frames(const Arguments& a, const std::vector<std::string>& files) {
  if (files.empty()) throw Bad_input("isocodec: no VOLUME given (see --help)");
  Frames f;
  const auto raw = raw_layout(a);
#ifdef ISOCODEC_WITH_OPENVDB
  // A sequence of .vdb files is read on one common box.
  if (std::all_of(files.begin(), files.end(), [](const std::string& s) { return isocodec::ends_with(s, ".vdb"); }))
    f.volumes = isocodec::read_openvdb(files);
  else
#endif
    for (const auto& file : files)
      for (auto& v : isocodec::read_volume(file, raw)) f.volumes.push_back(std::move(v));
  std::vector<double> isovalues;
  if (a.has("isovalues")) isovalues = parse_list(a, a.get("isovalues"), "--isovalues");
  else if (a.has("isovalue")) isovalues = {a.get_double("isovalue", 0)};
  else throw Bad_input("isocodec: give --isovalue A or --isovalues A1,A2,...");
  if (isovalues.size() > 1 && f.volumes.size() > 1 && isovalues.size() != f.volumes.size())
    throw Bad_input("isocodec: " + std::to_string(isovalues.size()) + " isovalues for " +
                    std::to_string(f.volumes.size()) + " volumes");
  const std::size_t n = std::max(isovalues.size(), f.volumes.size());
  for (std::size_t i = 0; i < n; ++i) {
    const ic::Scalar_grid& v = f.volumes[f.volumes.size() == 1 ? 0 : i];
    const double iso = isovalues[isovalues.size() == 1 ? 0 : i];
    const auto [lo, hi] = std::minmax_element(v.values.begin(), v.values.end());
    if (!(iso >= *lo && iso < *hi) || (inside_of(a) == ic::Inside::below && !(iso > *lo)))
      throw Bad_input("isocodec: isovalue " + std::to_string(iso) + " of frame " +
                      std::to_string(i) + " is outside the data range [" + std::to_string(*lo) +
                      ", " + std::to_string(*hi) + "]: the surface is empty");
    f.frames.push_back({&v, iso});
  }
  return f;
}

// Replaces the one %[0][width]d field of `pattern` by `i`; no field: the pattern itself.
std::string file_name(const std::string& pattern, std::size_t i, std::size_t frames) {
  const auto p = pattern.find('%');
  if (p == std::string::npos) {
    if (frames > 1)
      throw Bad_input("isocodec: " + std::to_string(frames) +
                      " frames need a pattern with a %d field, e.g. frame_%03d.off");
    return pattern;
  }
  std::size_t q = p + 1;
  while (q < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[q]))) ++q;
  if (q >= pattern.size() || pattern[q] != 'd' || pattern.find('%', q) != std::string::npos ||
      q - p > 4)
    throw Bad_input("isocodec: the pattern may hold one %d field (e.g. %03d), nothing else");
  const bool zero = pattern[p + 1] == '0';
  const int width = q > p + 1 ? std::atoi(pattern.substr(p + 1, q - p - 1).c_str()) : 0;
  std::ostringstream s;
  s << std::setfill(zero ? '0' : ' ') << std::setw(width) << i;
  return pattern.substr(0, p) + s.str() + pattern.substr(q + 1);
}

void write_mesh(const ic::Triangle_soup& soup, const std::string& file) {
  Mesh m;
  ic::to_polygon_mesh(soup, m);
  if (!CGAL::IO::write_polygon_mesh(file, m, CGAL::parameters::stream_precision(10)))
    throw Bad_input("isocodec: cannot write " + file + " (use .off, .obj, .ply or .stl)");
}

std::vector<std::uint8_t> read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw Bad_input("isocodec: cannot open " + file);
  const std::streamoff size = in.tellg();
  if (size > (std::streamoff(1) << 32)) throw Bad_input("isocodec: " + file + " is too large");
  std::vector<std::uint8_t> b(static_cast<std::size_t>(size));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(b.data()), size);
  return b;
}

std::string output(const Arguments& a) {
  if (!a.has("o")) throw Bad_input("isocodec: -o is required");
  return a.get("o");
}

int extract(const Arguments& a, const std::vector<std::string>& files) {
  if (a.has("isovalues")) throw Bad_input("isocodec: extract takes one --isovalue");
  const Frames f = load_frames(a, files);
  if (f.frames.size() != 1)
    throw Bad_input("isocodec: extract takes one 3-D volume (got " + std::to_string(f.frames.size()) + " frames)");
  const auto mesh = ic::extract_isosurface(*f.frames[0].volume, f.frames[0].isovalue, inside_of(a));
  if (mesh.triangles.empty()) throw Bad_input("isocodec: the surface is empty");
  write_mesh(mesh, output(a));
  std::cerr << "isocodec: " << mesh.points.size() << " vertices, " << mesh.triangles.size()
            << " triangles\n";
  return 0;
}

int encode(const Arguments& a, const std::vector<std::string>& files) {
  const std::string out = output(a);
  const Frames f = load_frames(a, files);
  ic::Encoder_options o;
  if (a.has("step") && a.has("bits")) throw Bad_input("isocodec: give --step or --bits, not both");
  o.normal_step = a.get_double("step", o.normal_step);
  o.tangential_factor = a.get_double("tangential-factor", o.tangential_factor);
  o.bits_per_vertex = a.get_double("bits", 0);
  if (a.has("bits") && !(o.bits_per_vertex > 0)) throw Bad_input("isocodec: --bits must be > 0");
  ic::check_options(o);
  command_line::Progress_bar bar("encoding", a.has("quiet"));
  command_line::Stopwatch watch;
  const ic::Encoded_stream s = ic::encode_isosurfaces(f.frames, inside_of(a), o, [&](std::size_t i) {
    bar.update(double(i + 1) / double(f.frames.size()), "frame " + std::to_string(i + 1));
  });
  const double encode_seconds = watch.seconds();
  bar.finish();
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    if (s.frames[i].vertices == 0)
      throw Bad_input("isocodec: the surface of frame " + std::to_string(i) + " is empty");
  std::ofstream os(out, std::ios::binary);
  os.write(reinterpret_cast<const char*>(s.bytes.data()), std::streamsize(s.bytes.size()));
  if (!os) throw Failure("isocodec: cannot write " + out);
  command_line::Stopwatch decode_watch;
  const auto meshes = ic::decode_isosurfaces(s.bytes);
  const double decode_seconds = decode_watch.seconds();
  std::size_t vertices = 0, conn = 0, geom = 0;
  for (const auto& fr : s.frames) {
    vertices += fr.vertices;
    conn += fr.connectivity_bytes();
    geom += fr.geometry_section_bytes();
  }
  const double bpv = 8.0 * double(s.bytes.size()) / double(vertices);
  std::cerr << "isocodec: " << s.frames.size() << " frames, " << vertices << " vertices, "
            << s.bytes.size() << " bytes (" << std::setprecision(4) << bpv
            << " bits/vertex: connectivity " << 8.0 * double(conn) / double(vertices)
            << ", geometry " << 8.0 * double(geom) / double(vertices) << ")\n";
  if (a.has("report")) {
    std::ofstream r(a.get("report"));
    r << std::setprecision(10) << "{\n  \"frames\": " << s.frames.size()
      << ",\n  \"vertices\": " << vertices << ",\n  \"stream_bytes\": " << s.bytes.size()
      << ",\n  \"connectivity_bytes\": " << conn << ",\n  \"geometry_bytes\": " << geom
      << ",\n  \"bits_per_vertex\": " << bpv
      << ",\n  \"connectivity_bits_per_vertex\": " << 8.0 * double(conn) / double(vertices)
      << ",\n  \"geometry_bits_per_vertex\": " << 8.0 * double(geom) / double(vertices)
      << ",\n  \"encode_seconds\": " << encode_seconds << ",\n  \"decode_seconds\": "
      << decode_seconds << ",\n  \"per_frame\": [";
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      const auto& fr = s.frames[i];
      r << (i ? "," : "") << "\n    {\"isovalue\": " << f.frames[i].isovalue
        << ", \"vertices\": " << fr.vertices << ", \"triangles\": " << meshes[i].triangles.size()
        << ", \"point_bytes\": " << fr.point_bytes << ", \"leaf_bytes\": " << fr.leaf_bytes
        << ", \"geometry_bytes\": " << fr.geometry_bytes
        << ", \"triangulation_bytes\": " << fr.diagonal_bytes << ", \"normal_step\": " << fr.normal_step
        << ", \"tangential_step\": " << fr.tangential_step << "}";
    }
    r << "\n  ]\n}\n";
    if (!r) throw Failure("isocodec: cannot write " + a.get("report"));
  }
  return 0;
}

ic::Stream_contents load_stream(const std::string& file) {
  const auto bytes = read_bytes(file);
  try {
    return ic::read_stream(bytes.data(), bytes.size());
  } catch (const ic::Corrupt_stream& e) {
    throw Bad_input("isocodec: " + file + ": " + e.what());
  }
}

int decode(const Arguments& a, const std::vector<std::string>& files) {
  if (files.size() != 1) throw Bad_input("isocodec: decode takes one STREAM");
  const std::string pattern = output(a);
  const ic::Stream_contents s = load_stream(files[0]);
  const int level = int(a.get_int("level", -1));
  if (a.has("level") && (level < 0 || level > s.header.exponent))
    throw Bad_input("isocodec: --level must be in 0.." + std::to_string(s.header.exponent));
  command_line::Progress_bar bar("decoding", a.has("quiet"));
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ic::Decoded_frame d;
    try {
      d = ic::decode_frame(s.header, s.frames[i], level);
    } catch (const ic::Corrupt_stream& e) {
      throw Bad_input("isocodec: " + files[0] + ": frame " + std::to_string(i) + ": " + e.what());
    }
    ic::to_world(d.mesh, s.header.spacing);
    write_mesh(d.mesh, file_name(pattern, i, s.frames.size()));
    bar.update(double(i + 1) / double(s.frames.size()), "frame " + std::to_string(i + 1));
  }
  return 0;
}

int info(const std::vector<std::string>& files) {
  if (files.size() != 1) throw Bad_input("isocodec: info takes one STREAM");
  const ic::Stream_contents s = load_stream(files[0]);
  const auto& h = s.header;
  std::cout << "grid: " << (1u << h.exponent) + 1 << "^3 lattice (octree depth " << h.exponent
            << "), volume " << h.dims[0] << "x" << h.dims[1] << "x" << h.dims[2] << ", spacing "
            << h.spacing[0] << " " << h.spacing[1] << " " << h.spacing[2] << ", inside "
            << (h.inside == ic::Inside::above ? "above" : "below") << " the isovalue\n"
            << "frames: " << s.frames.size() << "\n";
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const auto& f = s.frames[i];
    const std::size_t conn = f.sections[0].size() + f.sections[1].size();
    const double v = std::max<double>(1, f.vertex_count);
    const std::size_t geometry = f.sections[2].size() + f.sections[3].size();
    std::cout << "frame " << i << ": I-frame, isovalue " << f.isovalue << ", " << f.vertex_count
              << " vertices, connectivity " << conn << " B (" << std::setprecision(4)
              << 8 * conn / v << " bits/vertex), geometry " << geometry << " B (" << 8 * double(geometry) / v
              << " bits/vertex, of which triangulation " << f.sections[3].size() << " B), steps "
              << f.normal_step << " normal / " << f.tangential_step << " tangential\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("isocodec", [&] {
    Arguments a("isocodec", synopsis, description,
                {{"isovalue", "A", "isovalue (every frame)"},
                 {"isovalues", "A1,A2,...", "one isovalue per frame (a sequence)"},
                 {"inside", "above|below", "inside is above (default; .vdb: below) or below the isovalue"},
                 {"step", "D", "normal quantization step in voxels (default 1/32)"},
                 {"tangential-factor", "F", "tangential step = F * normal step (default 4)"},
                 {"bits", "B", "target bits per vertex (all sections); replaces --step"},
                 {"level", "L", "decode: stop after octree level L (0 .. depth)"},
                 {"report", "R.json", "encode: write sizes, rates and times as JSON"},
                 {"raw-dims", "NX,NY,NZ", "raw volume: dimensions"},
                 {"raw-type", "T", "raw volume: uint8 int8 uint16 int16 uint32 int32 float32 float64"},
                 {"raw-spacing", "SX,SY,SZ", "raw volume: voxel spacing (default 1,1,1)"},
                 {"raw-offset", "BYTES", "raw volume: header bytes to skip (default 0)"},
                 {"raw-big-endian", "", "raw volume: samples are big-endian"}});
    a.parse(argc, argv);
    if (a.help_requested()) {
      a.print_help(std::cout);
      return 0;
    }
    std::vector<std::string> p = a.positional();
    if (p.empty()) throw Bad_input("isocodec: give a command: extract, encode, decode or info (see --help)");
    const std::string command = p.front();
    p.erase(p.begin());
    try {
      if (command == "extract") return extract(a, p);
      if (command == "encode") return encode(a, p);
      if (command == "decode") return decode(a, p);
      if (command == "info") return info(p);
    } catch (const ic::Invalid_input& e) {
      throw Bad_input(std::string("isocodec: ") + e.what());
    } catch (const ic::Corrupt_stream& e) {
      throw Bad_input(std::string("isocodec: ") + e.what());
    }
    throw Bad_input("isocodec: unknown command '" + command + "' (see --help)");
  });
}
