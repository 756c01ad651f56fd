// SPDX-License-Identifier: LGPL-3.0-or-later
// isocodec: dual-contouring extraction and progressive coding of isosurfaces and of their
// time-varying sequences (I/P frames with block motion prediction).
#include <CGAL/Isosurface_compression/Codec.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>

#include "Command_line.h"
#include "Generated_sequences.h"
#include "Json_report.h"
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
    " [--mode ff|mp] [--gop N] [--b-frames N] [--block-size B] [--min-block-size b] [--search hierarchical|predictive]"
    " [--search-radius R] [--motion affine|translation] [--vertex-prediction full|normal] -o STREAM [--report R.json]\n"
    "       isocodec decode STREAM -o PATTERN [--level L]\n"
    "       isocodec info STREAM\n"
    "       isocodec demo [--sequence moving|merging|splitting|advected|deforming-2|deforming-4|deforming-8] [--size N] [--frames F]"
    " [-o STREAM]";

const char* description =
    "Progressive octree coding of isosurfaces (sign-grid octree, dual contouring, context-based\n"
    "arithmetic coding, local-frame geometry). VOLUME: .nii/.nii.gz (3-D or 4-D: one frame per\n"
    "time point), .vdb (OpenVDB float grid, e.g. a level set: inside below by default), .mhd\n"
    "or .mha (MetaImage, raw or zlib-compressed data), or a raw file with --raw-dims and\n"
    "--raw-type. Several volumes, a 4-D volume or a list of isovalues make a sequence of\n"
    "frames: with --mode mp (the default) a frame is predicted from the previous one by\n"
    "block motion (a P-frame) where that is smaller than coding it statically (an I-frame,\n"
    "as every frame with --mode ff); --b-frames N codes N frames between two such reference\n"
    "frames as B-frames, predicted from the reference frames before and after them (coded\n"
    "after both, decoded in display order); --gop N forces an I-frame every N frames, where\n"
    "decoding may start. MESH and\n"
    "PATTERN: .off, .obj, .ply or .stl; PATTERN may hold one %d-style field (e.g.\n"
    "frame_%03d.off) replaced by the frame number. Coordinates: voxel index times spacing.\n"
    "Steps are in voxels. info: the stream's grid, then per frame (coding order) its type, sizes,\n"
    "steps and, for P- and B-frames, their block-motion leaves (with a vector, affine) and unit\n"
    "blocks (predicted, in affine leaves), read from the stream alone; the totals last. demo: encodes a generated time-varying sequence both ways, decodes\n"
    "it and prints the gain of motion prediction over frame-by-frame coding.";

const char* type_letter(ic::Frame_type t) {
  return t == ic::Frame_type::intra ? "I" : t == ic::Frame_type::predicted ? "P" : "B";
}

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

ic::Encoder_options encoder_options(const Arguments& a) {
  ic::Encoder_options o;
  if (a.has("step") && a.has("bits")) throw Bad_input("isocodec: give --step or --bits, not both");
  o.normal_step = a.get_double("step", o.normal_step);
  o.tangential_factor = a.get_double("tangential-factor", o.tangential_factor);
  o.bits_per_vertex = a.get_double("bits", 0);
  if (a.has("bits") && !(o.bits_per_vertex > 0)) throw Bad_input("isocodec: --bits must be > 0");
  // A rate target is a frame-by-frame notion: --bits alone selects that mode.
  const std::string mode = a.get("mode", a.has("bits") ? "ff" : "mp");
  if (mode == "ff") o.mode = ic::Coding_mode::frame_by_frame;
  else if (mode == "mp") o.mode = ic::Coding_mode::motion_prediction;
  else throw Bad_input("isocodec: --mode expects 'ff' (frame by frame) or 'mp' (motion prediction)");
  const long gop = a.get_int("gop", 0);
  if (gop < 0) throw Bad_input("isocodec: --gop must be >= 0");
  o.gop = std::size_t(gop);
  const long b_frames = a.get_int("b-frames", long(o.b_frames));
  if (b_frames < 0 || b_frames > long(ic::max_b_frames))
    throw Bad_input("isocodec: --b-frames must be in 0.." + std::to_string(ic::max_b_frames));
  o.b_frames = std::size_t(b_frames);
  const long block = a.get_int("block-size", long(o.motion.block_size));
  if (block < 2 || block > 128) throw Bad_input("isocodec: --block-size must be in 2..128");
  o.motion.block_size = unsigned(block);
  auto splits_into = [&](long b) { return b >= 2 && block % b == 0 && ((block / b) & (block / b - 1)) == 0; };
  const long fallback = splits_into(long(o.motion.min_block_size)) ? long(o.motion.min_block_size) : block;
  const long smallest = a.get_int("min-block-size", fallback);
  if (!splits_into(smallest))
    throw Bad_input("isocodec: --min-block-size must be >= 2 and divide --block-size by a power of two");
  o.motion.min_block_size = unsigned(smallest);
  o.motion_step = a.get_double("motion-step", o.motion_step);
  const long radius = a.get_int("search-radius", o.motion.search_radius);
  if (radius < 0 || radius > 64) throw Bad_input("isocodec: --search-radius must be in 0..64");
  o.motion.search_radius = int(radius);
  const std::string search = a.get("search", "hierarchical");
  if (search != "hierarchical" && search != "predictive")
    throw Bad_input("isocodec: --search expects 'hierarchical' or 'predictive'");
  o.motion.hierarchical_search = search == "hierarchical";
  const std::string motion = a.get("motion", "affine");
  if (motion != "affine" && motion != "translation")
    throw Bad_input("isocodec: --motion expects 'affine' or 'translation'");
  o.motion.affine_motion = motion == "affine";
  const std::string prediction = a.get("vertex-prediction", "full");
  if (prediction != "full" && prediction != "normal")
    throw Bad_input("isocodec: --vertex-prediction expects 'full' or 'normal'");
  o.tangential_prediction = prediction == "full";
  ic::check_options(o);
  return o;
}

struct Totals {
  std::size_t vertices = 0, connectivity = 0, geometry = 0, motion = 0, predicted_geometry = 0,
              p_frames = 0, b_frames = 0, blocks = 0, predicted_blocks = 0, predicted_vertices = 0;
  explicit Totals(const std::vector<ic::Frame_statistics>& frames) {
    for (const auto& fr : frames) {
      vertices += fr.vertices;
      connectivity += fr.connectivity_bytes();
      geometry += fr.geometry_section_bytes();
      motion += fr.motion_section_bytes();
      predicted_geometry += fr.predicted_geometry_bytes;
      p_frames += fr.type == ic::Frame_type::predicted;
      b_frames += fr.type == ic::Frame_type::bidirectional;
      blocks += fr.blocks;
      predicted_blocks += fr.predicted_blocks;
      predicted_vertices += fr.predicted_vertices;
    }
  }
};

int encode(const Arguments& a, const std::vector<std::string>& files) {
  const std::string out = output(a);
  const Frames f = load_frames(a, files);
  const ic::Encoder_options o = encoder_options(a);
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
  const Totals t(s.frames);
  const double v = double(t.vertices);
  const double bpv = 8.0 * double(s.bytes.size()) / v;
  std::cerr << "isocodec: " << s.frames.size() << " frames (" << s.frames.size() - t.p_frames - t.b_frames
            << " I, " << t.p_frames << " P, " << t.b_frames << " B), " << t.vertices << " vertices, " << s.bytes.size() << " bytes ("
            << std::setprecision(4) << bpv << " bits/vertex: connectivity " << 8.0 * double(t.connectivity) / v
            << ", geometry " << 8.0 * double(t.geometry) / v << ", motion " << 8.0 * double(t.motion) / v << ")\n";
  if (a.has("report")) {
    command_line::Json per_frame = command_line::Json::array();
    for (const auto& fr : s.frames)
      per_frame.push_back({{"type", type_letter(fr.type)},
                           {"display_index", fr.display_index},
                           {"isovalue", f.frames[fr.display_index].isovalue},
                           {"vertices", fr.vertices},
                           {"triangles", meshes[fr.display_index].triangles.size()},
                           {"point_bytes", fr.point_bytes},
                           {"leaf_bytes", fr.leaf_bytes},
                           {"motion_bytes", fr.motion_section_bytes()},
                           {"predicted_geometry_bytes", fr.predicted_geometry_bytes},
                           {"unpredicted_geometry_bytes", fr.geometry_bytes},
                           {"triangulation_bytes", fr.diagonal_bytes},
                           {"blocks", fr.blocks},
                           {"predicted_blocks", fr.predicted_blocks},
                           {"affine_blocks", fr.affine_blocks},
                           {"backward_blocks", fr.backward_blocks},
                           {"bidirectional_blocks", fr.bidirectional_blocks},
                           {"predicted_vertices", fr.predicted_vertices},
                           {"bidirectional_vertices", fr.bidirectional_vertices},
                           {"i_coding_bytes", fr.intra_bytes},
                           {"predicted_coding_bytes", fr.predicted_bytes},
                           {"normal_step", fr.normal_step},
                           {"tangential_step", fr.tangential_step}});
    const command_line::Json report = {
        {"volumes", files},
        {"mode", o.mode == ic::Coding_mode::frame_by_frame ? "ff" : "mp"},
        {"gop", o.gop},
        {"b_frame_option", o.b_frames},
        {"block_size", o.motion.block_size},
        {"min_block_size", o.motion.min_block_size},
        {"vertex_prediction", o.tangential_prediction ? "full" : "normal"},
        {"frames", s.frames.size()},
        {"p_frames", t.p_frames},
        {"b_frames", t.b_frames},
        {"vertices", t.vertices},
        {"stream_bytes", s.bytes.size()},
        {"connectivity_bytes", t.connectivity},
        {"geometry_bytes", t.geometry},
        {"motion_bytes", t.motion},
        {"bits_per_vertex", bpv},
        {"connectivity_bits_per_vertex", 8.0 * double(t.connectivity) / v},
        {"geometry_bits_per_vertex", 8.0 * double(t.geometry) / v},
        {"predicted_block_share", t.blocks ? double(t.predicted_blocks) / double(t.blocks) : 0.0},
        {"predicted_vertex_share", double(t.predicted_vertices) / v},
        {"encode_seconds", encode_seconds},
        {"decode_seconds", decode_seconds},
        {"per_frame", per_frame}};
    command_line::write_json(a.get("report"), report);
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
  ic::Sequence_decoder decoder(s.header);
  const std::vector<std::size_t> display = ic::display_indices(s.frames);
  std::size_t written = 0;  // frames are written in display order
  auto write = [&](std::vector<ic::Decoded_frame> frames) {
    for (ic::Decoded_frame& d : frames) {
      ic::to_world(d.mesh, s.header.spacing);
      write_mesh(d.mesh, file_name(pattern, written++, s.frames.size()));
    }
  };
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    try {
      write(decoder.decode_in_display_order(s.frames[i], level));
    } catch (const ic::Corrupt_stream& e) {
      throw Bad_input("isocodec: " + files[0] + ": frame " + std::to_string(display[i]) + ": " + e.what());
    }
    bar.update(double(i + 1) / double(s.frames.size()), "frame " + std::to_string(i + 1));
  }
  write(decoder.flush());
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
            << "frames: " << s.frames.size() << " (coding order)\n";
  const std::vector<std::size_t> display = ic::display_indices(s.frames);
  ic::Motion_statistics total;
  std::size_t predicted_frames = 0;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const auto& f = s.frames[i];
    const bool p = f.type != ic::Frame_type::intra;
    ic::Motion_statistics m;
    try {
      m = ic::motion_statistics(h, f);
    } catch (const ic::Corrupt_stream& e) {
      throw Bad_input("isocodec: " + files[0] + ": frame " + std::to_string(display[i]) + ": " + e.what());
    }
    const std::size_t conn = f.sections[0].size() + f.sections[1].size();
    const double v = std::max<double>(1, f.vertex_count);
    const std::size_t flips = f.sections.back().size();
    std::size_t geometry = flips;
    for (std::size_t k = p ? 4 : 2; k + 1 < f.sections.size(); ++k) geometry += f.sections[k].size();
    std::cout << "frame " << i << ": " << type_letter(f.type) << "-frame" << (f.reference ? "" : " (not a reference)")
              << ", displayed " << display[i] << ", isovalue " << f.isovalue << ", "
              << f.vertex_count << " vertices, connectivity " << conn << " B (" << std::setprecision(4)
              << 8 * conn / v << " bits/vertex)";
    if (p)
      std::cout << ", motion " << f.sections[2].size() + f.sections[3].size() << " B (" << m.leaves << " leaves, "
                << m.motion_leaves << " with a vector, affine leaves " << m.affine_leaves << "; unit blocks "
                << m.blocks << ", predicted " << m.predicted_blocks << ", in affine leaves " << m.affine_blocks << ")";
    std::cout << ", geometry " << geometry << " B (" << 8 * double(geometry) / v << " bits/vertex, ";
    if (p) std::cout << "predicted " << f.sections[4].size() << " B, unpredicted " << f.sections[5].size() << " B, ";
    std::cout << "triangulation " << flips << " B), steps " << f.normal_step << " normal / "
              << f.tangential_step << " tangential\n";
    predicted_frames += p;
    total.blocks += m.blocks;
    total.predicted_blocks += m.predicted_blocks;
    total.affine_blocks += m.affine_blocks;
    total.leaves += m.leaves;
    total.motion_leaves += m.motion_leaves;
    total.affine_leaves += m.affine_leaves;
  }
  std::cout << "motion of the " << predicted_frames << " P- and B-frames: " << total.leaves << " leaves, "
            << total.motion_leaves << " with a vector, affine leaves " << total.affine_leaves << "; unit blocks "
            << total.blocks << ", predicted " << total.predicted_blocks << ", in affine leaves " << total.affine_blocks
            << "\n";
  return 0;
}

// Encodes a generated sequence frame by frame and with motion prediction, checks that the
// decoded frames are within the quantization bound of the frame-by-frame ones, and prints the
// gain.
int demo(const Arguments& a) {
  const std::string name = a.get("sequence", "merging");
  const long size = a.get_int("size", 97), frames = a.get_int("frames", 12);
  if (size < 9 || size > 511) throw Bad_input("isocodec: --size must be in 9..511");
  if (frames < 2 || frames > 1000) throw Bad_input("isocodec: --frames must be in 2..1000");
  isocodec::Generated_sequence seq;
  try {
    seq = isocodec::generate_sequence(name, std::size_t(size), std::size_t(frames));
  } catch (const std::invalid_argument& e) {
    throw Bad_input(std::string("isocodec: ") + e.what());
  }
  std::vector<ic::Volume_frame> input;
  for (const auto& v : seq.volumes) input.push_back({&v, seq.isovalue});
  ic::Encoder_options o = encoder_options(a);
  o.mode = ic::Coding_mode::frame_by_frame;
  const ic::Encoded_stream ff = ic::encode_isosurfaces(input, seq.inside, o);
  o.mode = ic::Coding_mode::motion_prediction;
  command_line::Stopwatch watch;
  const ic::Encoded_stream mp = ic::encode_isosurfaces(input, seq.inside, o);
  const double encode_seconds = watch.seconds();
  command_line::Stopwatch decode_watch;
  const auto decoded = ic::decode_isosurfaces(mp.bytes);
  const double decode_seconds = decode_watch.seconds();
  const auto reference = ic::decode_isosurfaces(ff.bytes);
  double worst = 0;
  for (std::size_t i = 0; i < decoded.size(); ++i) {
    if (decoded[i].triangles != reference[i].triangles)
      throw Failure("isocodec: demo: frame " + std::to_string(i) + " decodes to other triangles");
    for (std::size_t k = 0; k < decoded[i].points.size(); ++k)
      worst = std::max(worst, std::sqrt(ic::internal::squared_distance(decoded[i].points[k], reference[i].points[k])));
  }
  // Each decoding is within half a tangential step per tangent axis of the exact vertices, and
  // along the normal within a normal step (predicted vertices) plus the closed-loop correction.
  const double ts = o.normal_step * o.tangential_factor;
  const double along_normal = o.normal_step + ic::internal::max_closed_loop_correction * ts;
  const double bound = 2 * std::sqrt(0.5 * ts * ts + along_normal * along_normal);
  if (worst > bound)
    throw Failure("isocodec: demo: decoded vertices differ by more than the quantization bounds allow");
  const Totals t(mp.frames);
  std::cout << "isocodec demo: generated sequence '" << name << "', " << frames << " frames of " << size
            << "^3, " << t.vertices / std::size_t(frames) << " vertices per frame, normal step " << o.normal_step
            << "\n  frame by frame:    " << ff.bytes.size() << " bytes\n  motion prediction: " << mp.bytes.size()
            << " bytes (" << t.p_frames << " P-frames, " << t.b_frames << " B-frames, " << std::setprecision(3)
            << 100.0 * double(t.predicted_vertices) / double(t.vertices) << "% of vertices predicted, motion "
            << 100.0 * double(t.motion) / double(mp.bytes.size()) << "% of the stream)\n  gain: "
            << 100.0 * (1 - double(mp.bytes.size()) / double(ff.bytes.size())) << "%; encoded in " << encode_seconds
            << " s, decoded at " << double(frames) / decode_seconds
            << " frames/s\n  decoded frames: the frame-by-frame triangles, vertices within " << worst
            << " voxel of the frame-by-frame ones (their quantization bounds allow " << bound << ")\n";
  if (a.has("o")) {
    std::ofstream os(a.get("o"), std::ios::binary);
    os.write(reinterpret_cast<const char*>(mp.bytes.data()), std::streamsize(mp.bytes.size()));
    if (!os) throw Failure("isocodec: cannot write " + a.get("o"));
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
                 {"bits", "B", "target bits per vertex (all sections); replaces --step; implies --mode ff"},
                 {"mode", "ff|mp", "frame by frame, or motion prediction (default)"},
                 {"gop", "N", "mp: an I-frame every N frames (default 0: only the first)"},
                 {"b-frames", "N", "mp: B-frames between two reference frames, predicted from both (default " +
                                       std::to_string(ic::Encoder_options().b_frames) + ", at most 16)"},
                 {"block-size", "B", "mp: macroblock edge in voxels (default 16)"},
                 {"min-block-size", "b", "mp: smallest block of a macroblock's octree split, B / 2^k voxels "
                                         "(default 4; B: fixed-size blocks)"},
                 {"motion-step", "D", "mp: motion vector quantization step in voxels (default 1/64)"},
                 {"search", "hierarchical|predictive",
                  "mp: motion search: predictive from neighbouring and previous vectors, then coarse to fine "
                  "over downsampled distances where that fails (default), or the predictive one alone"},
                 {"search-radius", "R", "mp: motion search range in voxels per axis (default 32, at most 64)"},
                 {"motion", "affine|translation",
                  "mp: P- and B-frame block motion: leaves of 8^3 voxels or more also affine where the rate "
                  "model prefers it, each P- and B-frame also coded with translations only and the smaller "
                  "coding kept (default affine; about twice the P- and B-frame encoding time), or translations "
                  "only"},
                 {"vertex-prediction", "full|normal",
                  "mp: predict every component of a vertex (default), or the normal one only as in the text"},
                 {"sequence", "NAME", "demo: moving, merging (default), splitting, advected, deforming-2, deforming-4 or deforming-8"},
                 {"size", "N", "demo: grid size (default 97)"},
                 {"frames", "F", "demo: frame count (default 12)"},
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
    if (p.empty()) throw Bad_input("isocodec: give a command: extract, encode, decode, info or demo (see --help)");
    const std::string command = p.front();
    p.erase(p.begin());
    try {
      if (command == "extract") return extract(a, p);
      if (command == "encode") return encode(a, p);
      if (command == "decode") return decode(a, p);
      if (command == "info") return info(p);
      if (command == "demo") return demo(a);
    } catch (const ic::Invalid_input& e) {  // Corrupt_stream too
      throw Bad_input(std::string("isocodec: ") + e.what());
    }
    throw Bad_input("isocodec: unknown command '" + command + "' (see --help)");
  });
}
