// SPDX-License-Identifier: LGPL-3.0-or-later
// Rate/distortion benchmark of the isosurface codec against Draco and an xz baseline, on
// the dual-contouring surface of real and analytic volumes; with --sequences, of
// time-varying coding (motion prediction, MP) against frame-by-frame coding (FF) and Draco per
// frame on generated and real sequences. Writes JSON.
//
// Distortion of a decoded mesh: symmetric RMS of vertex-to-surface distances and the
// bounded-error symmetric Hausdorff distance (CGAL, error bound 10% of the largest vertex
// distance or 2e-5 of the diagonal; surfaces under 200k vertices), both to the uncompressed dual-contouring surface
// and relative to its bounding-box diagonal.
// Peers, on the same surface: Draco (library, best-compression speed 0, position quantization
// bits varied) and the sign grid compressed with xz plus each vertex quantized in its cell
// (b bits per coordinate, bit-packed, xz-compressed).
// Sequences: per normal step, FF and MP streams of the whole sequence; distortion = the RMS
// over frames of each frame's symmetric RMS distance to its uncompressed surface, relative
// to the first frame's bounding-box diagonal (the text's figure 2.8 measure); times per frame
// (decoding: the fastest of three runs). With --b-frames, MP with 0, 1, 2 and 3 B-frames at
// three steps around the median one (bytes at equal distortion: make_report.py); with
// --b-frame-motion, one B-frame with affine leaves against translations only.
#include "Analytic_volumes.h"
#include "Command_line.h"
#include "Draco_peer.h"
#include "Generated_sequences.h"
#include "Json_report.h"
#include "Volume_io.h"

#include <CGAL/Isosurface_compression/Codec.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh.h>

#include <lzma.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <iostream>
#include <limits>

namespace ic = CGAL::Isosurface_compression;
namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
using command_line::Json;

namespace {

struct Dataset {
  std::string name, kind;
  std::vector<ic::Scalar_grid> volumes;  // one
  double isovalue;
  ic::Inside inside;
};

struct Distortion {
  double rms = 0, hausdorff = 0;
};

class Reference {
public:
  explicit Reference(const ic::Triangle_soup& soup) {
    ic::to_polygon_mesh(soup, mesh_);
    tree_ = std::make_unique<Tree>(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_->accelerate_distance_queries();
    const CGAL::Bbox_3 b = PMP::bbox(mesh_);
    diagonal_ = std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                          CGAL::square(b.zmax() - b.zmin()));
  }
  double diagonal() const { return diagonal_; }
  const Mesh& mesh() const { return mesh_; }

  Distortion distortion(const ic::Triangle_soup& soup, bool hausdorff) const {
    Mesh m;
    ic::to_polygon_mesh(soup, m);
    Tree t(faces(m).first, faces(m).second, m);
    t.accelerate_distance_queries();
    double sum = 0, worst = 0;
    for (auto v : m.vertices()) {
      const double d2 = tree_->squared_distance(m.point(v));
      sum += d2;
      worst = std::max(worst, d2);
    }
    for (auto v : mesh_.vertices()) {
      const double d2 = t.squared_distance(mesh_.point(v));
      sum += d2;
      worst = std::max(worst, d2);
    }
    Distortion d;
    d.rms = std::sqrt(sum / double(m.number_of_vertices() + mesh_.number_of_vertices())) / diagonal_;
    // The largest vertex distance is a lower bound of the Hausdorff distance; CGAL's bounded
    // error computation then refines it to within 10% of that bound.
    if (hausdorff)
      d.hausdorff = PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                        m, mesh_, std::max(0.1 * std::sqrt(worst), 2e-5 * diagonal_)) /
                    diagonal_;
    return d;
  }

private:
  Mesh mesh_;
  std::unique_ptr<Tree> tree_;
  double diagonal_ = 1;
};

std::vector<std::uint8_t> xz(const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(in.size() + in.size() / 2 + 1024);
  std::size_t pos = 0;
  if (lzma_easy_buffer_encode(9 | LZMA_PRESET_EXTREME, LZMA_CHECK_NONE, nullptr, in.data(),
                              in.size(), out.data(), &pos, out.size()) != LZMA_OK)
    throw std::runtime_error("xz compression failed");
  out.resize(pos);
  return out;
}

struct Rate_point {
  std::string parameter;
  Json value;  // of the parameter: a step, or a number of bits
  std::size_t bytes = 0, connectivity_bytes = 0, geometry_bytes = 0;
  double encode_seconds = 0, decode_seconds = 0;
  Distortion distortion;
};

// Draco on the reference surface with `bits` position quantization bits.
Rate_point draco_point(const ic::Triangle_soup& ref, int bits, const Reference& r, bool hausdorff) {
  Rate_point out;
  out.parameter = "quantization_bits";
  out.value = bits;
  const Draco_result d = draco_round_trip(ref, bits);
  out.bytes = d.bytes;
  out.encode_seconds = d.encode_seconds;
  out.decode_seconds = d.decode_seconds;
  out.distortion = r.distortion(d.decoded, hausdorff);
  return out;
}

// The xz baseline: sign bits of the volume + b-bit in-cell coordinates, each part xz-compressed.
Rate_point xz_point(const ic::Scalar_grid& v, const ic::Sign_grid& g,
                    const std::vector<ic::Cell_key>& cells,
                    const std::vector<std::array<double, 3>>& exact, int bits, const Reference& r,
                    bool hausdorff) {
  Rate_point out;
  out.parameter = "bits_per_coordinate";
  out.value = bits;
  command_line::Stopwatch watch;
  std::vector<std::uint8_t> signs((v.values.size() + 7) / 8, 0);
  std::size_t i = 0;
  for (std::size_t z = 0; z < v.dims[2]; ++z)
    for (std::size_t y = 0; y < v.dims[1]; ++y)
      for (std::size_t x = 0; x < v.dims[0]; ++x, ++i)
        if (g.get(std::uint32_t(x + 1), std::uint32_t(y + 1), std::uint32_t(z + 1)))
          signs[i / 8] |= std::uint8_t(1u << (i % 8));
  std::vector<std::uint8_t> packed;
  std::uint64_t acc = 0;
  int filled = 0;
  std::vector<std::array<double, 3>> decoded;
  const double levels = double(1u << bits);
  ic::internal::for_each_cell_vertex(g, cells, 1, [&](std::size_t, const std::array<std::uint32_t, 3>& o,
                                                      unsigned, unsigned) {
    const auto& p = exact[decoded.size()];
    std::array<double, 3> d;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t q = std::uint32_t(std::clamp(std::floor((p[k] - o[k]) * levels), 0.0, levels - 1));
      d[k] = o[k] + (q + 0.5) / levels;
      acc |= std::uint64_t(q) << filled;
      filled += bits;
      while (filled >= 8) {
        packed.push_back(std::uint8_t(acc));
        acc >>= 8;
        filled -= 8;
      }
    }
    decoded.push_back(d);
  });
  if (filled > 0) packed.push_back(std::uint8_t(acc));
  out.connectivity_bytes = xz(signs).size();
  out.geometry_bytes = xz(packed).size();
  out.bytes = out.connectivity_bytes + out.geometry_bytes;
  out.encode_seconds = watch.seconds();
  ic::Triangle_soup soup = ic::internal::contour_cells(g, cells, 1, decoded);
  ic::to_world(soup, v.spacing);
  out.distortion = r.distortion(soup, hausdorff);
  return out;
}

Rate_point codec_point(const Dataset& d, double step, double tangential_factor, const Reference& r, bool hausdorff) {
  Rate_point out;
  out.parameter = "normal_step";
  out.value = step;
  ic::Encoder_options o;
  o.normal_step = step;
  o.tangential_factor = tangential_factor;
  command_line::Stopwatch enc_watch;
  const ic::Encoded_stream s = ic::encode_isosurfaces({{&d.volumes[0], d.isovalue}}, d.inside, o);
  out.encode_seconds = enc_watch.seconds();
  out.bytes = s.bytes.size();
  out.connectivity_bytes = s.frames[0].connectivity_bytes();
  out.geometry_bytes = s.frames[0].geometry_section_bytes();
  command_line::Stopwatch dec_watch;
  const auto meshes = ic::decode_isosurfaces(s.bytes);
  out.decode_seconds = dec_watch.seconds();
  out.distortion = r.distortion(meshes[0], hausdorff);
  return out;
}

Json points_json(const std::vector<Rate_point>& points, std::size_t vertices) {
  Json out = Json::array();
  for (const Rate_point& p : points)
    out.push_back({{p.parameter, p.value},
                   {"bytes", p.bytes},
                   {"connectivity_bytes", p.connectivity_bytes},
                   {"geometry_bytes", p.geometry_bytes},
                   {"bits_per_vertex", 8.0 * double(p.bytes) / double(vertices)},
                   {"rms", p.distortion.rms},
                   {"hausdorff", p.distortion.hausdorff},
                   {"encode_seconds", p.encode_seconds},
                   {"decode_seconds", p.decode_seconds}});
  return out;
}

// The static datasets whose name contains `only` (all when it is empty); volumes of the others
// are not read.
std::vector<Dataset> datasets(const std::string& shared, bool quick, const std::string& only) {
  std::vector<Dataset> out;
  const std::string v = shared + "/volumes/";
  auto selected = [&](const std::string& name) { return name.find(only) != std::string::npos; };
  auto add_file = [&](const std::string& name, const std::string& kind, const std::string& file,
                      std::vector<double> isovalues, const isocodec::Raw_layout& raw = {},
                      ic::Inside inside = ic::Inside::above) {
    if (!selected(name)) return;
    if (!std::filesystem::exists(file)) {
      std::cerr << "benchmark: skipping " << name << " (" << file << " not found)\n";
      return;
    }
    auto volumes = isocodec::read_volume(file, raw);
    volumes.resize(1);
    for (double iso : isovalues)
      out.push_back({name + " @" + std::to_string(int(iso)), kind, volumes, iso, inside});
  };
  add_file("HeadMRVolume MRI head", "MRI head", v + "mri_static/HeadMRVolume.mhd", {40, 90});
  isocodec::Raw_layout iron;
  iron.dims = {{68, 68, 68}};
  iron.type = "uint8";
  iron.offset = 210;
  add_file("ironProt density", "simulation density", v + "sim_static/ironProt.vtk", {50, 128}, iron);
  add_file("avg152T1 MRI head", "MRI head", v + "mri_static/avg152T1_RL_nifti.nii.gz", {50, 100});
#ifdef ISOCODEC_WITH_OPENVDB
  for (const char* frame : {"08", "16"})
    add_file(std::string("Enright level set frame ") + frame, "OpenVDB level set",
             v + "synthetic_enright/enright_" + frame + ".vdb", {0}, {}, ic::Inside::below);
#endif
  const std::size_t n = quick ? 64 : 96;
  if (selected("sphere"))
    out.push_back({"sphere", "analytic", {test_volumes::sphere(n, 0.37 * double(n))}, 0, ic::Inside::below});
  if (selected("torus"))
    out.push_back({"torus", "analytic", {test_volumes::torus(n, 0.3 * double(n), 0.11 * double(n))}, 0,
                   ic::Inside::below});
  if (selected("gyroid"))
    out.push_back({"gyroid", "analytic", {test_volumes::gyroid(n, double(n) / 4)}, 0, ic::Inside::below});
  if (!quick) {  // the large heads (0.4M and 1.3M vertices): one isovalue each, for time
    add_file("MNI152 2009 MRI head", "MRI head", v + "mri_static/MNI152_2009_template.nii.gz", {500});
    // uint8 like HeadMRVolume and avg152T1: their lower isovalue.
    add_file("chris_t1 MRI head", "MRI head", v + "mri_static/chris_t1.nii.gz", {40});
  }
  return out;
}

// ---------------------------------------------------------------- time-varying sequences

struct Sequence {
  std::string name, kind;
  std::vector<ic::Scalar_grid> volumes;
  std::vector<double> isovalues;
  ic::Inside inside;
};

struct Sequence_point {
  Json step;  // the normal step, or Draco's quantization bits
  std::size_t bytes = 0, motion_bytes = 0, connectivity_bytes = 0, p_frames = 0, b_frames = 0, predicted_vertices = 0;
  std::size_t p_frame_connectivity_bytes = 0, p_frame_bytes = 0, b_frame_bytes = 0, b_frame_affine_blocks = 0;
  double rms = 0, encode_seconds_per_frame = 0, decode_seconds_per_frame = 0;
};

// The uncompressed surfaces of a sequence (world units) and their distance references.
struct Sequence_references {
  std::vector<std::unique_ptr<Reference>> frames;
  std::size_t vertices = 0;
  explicit Sequence_references(const Sequence& s) {
    for (std::size_t i = 0; i < s.volumes.size(); ++i) {
      const ic::Triangle_soup soup = ic::extract_isosurface(s.volumes[i], s.isovalues[i], s.inside);
      vertices += soup.points.size();
      frames.push_back(std::make_unique<Reference>(soup));
    }
  }
  // RMS over frames of the per-frame RMS, relative to the first frame's diagonal.
  double rms(const std::vector<ic::Triangle_soup>& decoded) const {
    double sum = 0;
    for (std::size_t i = 0; i < decoded.size(); ++i) {
      const double r = frames[i]->distortion(decoded[i], false).rms * frames[i]->diagonal();
      sum += r * r;
    }
    return std::sqrt(sum / double(decoded.size())) / frames[0]->diagonal();
  }
};

Sequence_point sequence_point(const Sequence& s, const Sequence_references& r, const ic::Encoder_options& o) {
  std::vector<ic::Volume_frame> frames;
  for (std::size_t i = 0; i < s.volumes.size(); ++i) frames.push_back({&s.volumes[i], s.isovalues[i]});
  Sequence_point p;
  p.step = o.normal_step;
  command_line::Stopwatch enc;
  const ic::Encoded_stream e = ic::encode_isosurfaces(frames, s.inside, o);
  p.encode_seconds_per_frame = enc.seconds() / double(frames.size());
  // Decoding time: the fastest of three runs (the machine is shared with other builds).
  std::vector<ic::Triangle_soup> decoded;
  p.decode_seconds_per_frame = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 3; ++run) {
    command_line::Stopwatch dec;
    decoded = ic::decode_isosurfaces(e.bytes);
    p.decode_seconds_per_frame = std::min(p.decode_seconds_per_frame, dec.seconds() / double(frames.size()));
  }
  p.bytes = e.bytes.size();
  for (const auto& f : e.frames) {
    p.motion_bytes += f.motion_section_bytes();
    p.connectivity_bytes += f.connectivity_bytes();
    if (f.type == ic::Frame_type::predicted) {
      ++p.p_frames;
      p.p_frame_connectivity_bytes += f.connectivity_bytes();
      p.p_frame_bytes += f.section_bytes();
    }
    if (f.type == ic::Frame_type::bidirectional) {
      ++p.b_frames;
      p.b_frame_bytes += f.section_bytes();
      p.b_frame_affine_blocks += f.affine_blocks;
    }
    p.predicted_vertices += f.predicted_vertices;
  }
  p.rms = r.rms(decoded);
  return p;
}

Sequence_point draco_sequence_point(const Sequence& s, const Sequence_references& r, int bits) {
  Sequence_point p;
  p.step = bits;
  std::vector<ic::Triangle_soup> decoded;
  for (std::size_t i = 0; i < s.volumes.size(); ++i) {
    const ic::Triangle_soup soup = ic::extract_isosurface(s.volumes[i], s.isovalues[i], s.inside);
    const Draco_result d = draco_round_trip(soup, bits);
    p.bytes += d.bytes;
    p.encode_seconds_per_frame += d.encode_seconds / double(s.volumes.size());
    p.decode_seconds_per_frame += d.decode_seconds / double(s.volumes.size());
    decoded.push_back(d.decoded);
  }
  p.rms = r.rms(decoded);
  return p;
}

Json sequence_points_json(const std::string& name, const std::vector<Sequence_point>& points) {
  Json out = Json::array();
  for (const Sequence_point& p : points)
    out.push_back({{name == "draco" ? "quantization_bits" : "normal_step", p.step},
                   {"bytes", p.bytes},
                   {"motion_bytes", p.motion_bytes},
                   {"connectivity_bytes", p.connectivity_bytes},
                   {"p_frames", p.p_frames},
                   {"b_frames", p.b_frames},
                   {"predicted_vertices", p.predicted_vertices},
                   {"p_frame_connectivity_bytes", p.p_frame_connectivity_bytes},
                   {"p_frame_section_bytes", p.p_frame_bytes},
                   {"b_frame_section_bytes", p.b_frame_bytes},
                   {"b_frame_affine_blocks", p.b_frame_affine_blocks},
                   {"rms", p.rms},
                   {"encode_seconds_per_frame", p.encode_seconds_per_frame},
                   {"decode_seconds_per_frame", p.decode_seconds_per_frame}});
  return out;
}

// Frame-by-frame coding at steps 1/24, 1/32 and 1/48, against which gains are read at equal RMS.
Json frame_by_frame_steps_json(const Sequence& s, const Sequence_references& r) {
  ic::Encoder_options o;
  o.mode = ic::Coding_mode::frame_by_frame;
  std::vector<Sequence_point> points;
  for (double step : {1.0 / 24, 1.0 / 32, 1.0 / 48}) {
    o.normal_step = step;
    points.push_back(sequence_point(s, r, o));
  }
  return sequence_points_json("ff_steps", points);
}

// A sequence's entry in the results, before its points.
Json sequence_json(const Sequence& s, const Sequence_references& r) {
  const auto& d = s.volumes[0].dims;
  return {{"name", s.name}, {"kind", s.kind}, {"dims", {d[0], d[1], d[2]}}, {"frames", s.volumes.size()},
          {"vertices", r.vertices}, {"stream_version", ic::stream_version}};
}

// The q-quantile of a volume's values (isovalues of the real sequences).
double quantile(const ic::Scalar_grid& v, double q) {
  std::vector<float> values = v.values;
  auto it = values.begin() + std::ptrdiff_t(q * double(values.size() - 1));
  std::nth_element(values.begin(), it, values.end());
  return *it;
}

// Whether `name` contains one of the comma-separated parts of `filter` (empty: all).
bool selected(const std::string& name, const std::string& filter) {
  if (filter.empty()) return true;
  std::size_t from = 0;
  for (std::size_t comma; from <= filter.size(); from = comma + 1) {
    comma = std::min(filter.find(',', from), filter.size());
    const std::string part = filter.substr(from, comma - from);
    if (!part.empty() && name.find(part) != std::string::npos) return true;
  }
  return false;
}

std::vector<Sequence> sequences(const std::string& shared, bool quick, const std::string& filter,
                                std::size_t generated_frames = 20) {
  std::vector<Sequence> out;
  const std::size_t frames = quick ? 8 : generated_frames;
  for (std::size_t n : {std::size_t(129), std::size_t(257)}) {
    if (quick && n > 129) continue;
    for (const std::string& name : isocodec::generated_sequence_names()) {
      if (n > 129 && name != "merging" && name != "advected") continue;  // 257^3: two, for time
      if (!selected(name + " " + std::to_string(n) + "^3", filter)) continue;
      std::cerr << "benchmark: generating " << name << " " << n << "^3\n";
      isocodec::Generated_sequence g = isocodec::generate_sequence(name, n, frames);
      out.push_back({name + " " + std::to_string(n) + "^3", name == "advected" ? "advected level set" : "blobs",
                     std::move(g.volumes), std::vector<double>(frames, g.isovalue), g.inside});
    }
  }
  const std::string v = shared + "/volumes/";
  auto skip = [](const std::string& what, const std::string& file) {
    std::cerr << "benchmark: skipping " << what << " (" << file << " not found)\n";
  };
#ifdef ISOCODEC_WITH_OPENVDB
  if (selected("Enright level set (OpenVDB)", filter)) {
    std::vector<std::string> files;
    for (int i = 0; i < 25; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "synthetic_enright/enright_%02d.vdb", i);
      if (std::filesystem::exists(v + name)) files.push_back(v + name);
    }
    if (files.size() == 25) {
      if (quick) files.resize(8);
      auto volumes = isocodec::read_openvdb(files);
      const std::size_t count = volumes.size();
      out.push_back({"Enright level set (OpenVDB)", "level set", std::move(volumes), std::vector<double>(count, 0.0),
                     ic::Inside::below});
    } else {
      skip("the Enright sequence", v + "synthetic_enright/");
    }
  }
#endif
  for (const char* file : {"pcasl.nii.gz", "mpld_asl.nii.gz", "nibabel_example4d.nii.gz"}) {
    const std::string path = v + "mri_4d/" + file;
    if (!selected(std::string("4-D MRI ") + file, filter)) continue;
    if (!std::filesystem::exists(path)) {
      skip(file, path);
      continue;
    }
    auto volumes = isocodec::read_volume(path, {});
    if (volumes.size() < 2) continue;
    if (volumes.size() > frames) volumes.resize(frames);
    const double iso = quantile(volumes[0], 0.7);
    const std::size_t count = volumes.size();
    out.push_back({std::string("4-D MRI ") + file, "MRI time series", std::move(volumes),
                   std::vector<double>(count, iso), ic::Inside::above});
  }
  const std::string head = v + "mri_static/HeadMRVolume.mhd";
  if (!selected("HeadMRVolume isovalue sweep", filter)) return out;
  if (std::filesystem::exists(head)) {
    auto volume = isocodec::read_volume(head, {});
    volume.resize(1);
    Sequence s{"HeadMRVolume isovalue sweep", "MRI isovalue sweep", {}, {}, ic::Inside::above};
    const std::size_t count = quick ? 8 : 36;  // the text's head-scan sequence has 36
    for (std::size_t i = 0; i < count; ++i) {
      s.volumes.push_back(volume[0]);
      s.isovalues.push_back(40 + 60.0 * double(i) / double(count - 1));
    }
    out.push_back(std::move(s));
  } else {
    skip("the head-scan sweep", head);
  }
  return out;
}

// Each run writes its results to `path` after every dataset or sequence, so that an interrupted
// run leaves the finished ones as valid JSON.
int run_sequences(const std::string& shared, bool quick, const std::string& filter, const std::string& path) {
  Json results = {{"sequences", Json::array()}};
  command_line::write_json(path, results);
  for (const Sequence& s : sequences(shared, quick, filter)) {
    std::cerr << "benchmark: sequence " << s.name << "\n";
    const Sequence_references r(s);
    std::vector<Sequence_point> ff, mp, mp_static_connectivity, mp_normal_prediction, draco;
    ic::Encoder_options o;
    for (double step : {1.0 / 8, 1.0 / 16, 1.0 / 32, 1.0 / 64, 1.0 / 128}) {
      o.normal_step = step;
      o.mode = ic::Coding_mode::frame_by_frame;
      ff.push_back(sequence_point(s, r, o));
      o.mode = ic::Coding_mode::motion_prediction;
      mp.push_back(sequence_point(s, r, o));
    }
    // P-frame connectivity coded statically, as in the text (the median step only, for time).
    o.normal_step = 1.0 / 32;
    o.predicted_sign_contexts = false;
    mp_static_connectivity.push_back(sequence_point(s, r, o));
    // Only the normal component of a vertex prediction used, as in the text (1/32 only).
    o.predicted_sign_contexts = true;
    o.tangential_prediction = false;
    mp_normal_prediction.push_back(sequence_point(s, r, o));
    for (int bits : {10, 12, 14}) draco.push_back(draco_sequence_point(s, r, bits));
    Json entry = sequence_json(s, r);
    entry["ff"] = sequence_points_json("ff", ff);
    entry["mp"] = sequence_points_json("mp", mp);
    entry["mp_static_connectivity"] = sequence_points_json("mp_static_connectivity", mp_static_connectivity);
    entry["mp_normal_prediction"] = sequence_points_json("mp_normal_prediction", mp_normal_prediction);
    entry["draco"] = sequence_points_json("draco", draco);
    results["sequences"].push_back(entry);
    command_line::write_json(path, results);
  }
  return 0;
}

// Motion models at the median step 1/32: FF, fixed 8^3 blocks with the predictive search of
// +-4 voxels, fixed 8^3 blocks with the hierarchical search, variable 16^3 -> 8^3 blocks, all
// three with translations only, and variable 16^3 -> 4^3 blocks with the hierarchical search
// with translations only and with affine leaves (the default), on the deforming metaballs and
// the real sequences (`filter`); generated sequences of `frames` frames. FF also at steps 1/24
// and 1/48 ("ff_steps"), so that the gains can be read at equal RMS distortion.
int run_motion_models(const std::string& shared, const std::string& filter, std::size_t frames, const std::string& path) {
  struct Model {
    const char* name;
    ic::Coding_mode mode;
    unsigned block, smallest;
    bool hierarchical;
    int radius;
    bool affine;
  };
  const Model models[] = {
      {"ff", ic::Coding_mode::frame_by_frame, 16, 4, true, 32, true},
      {"mp_fixed8_predictive_r4", ic::Coding_mode::motion_prediction, 8, 8, false, 4, false},
      {"mp_fixed8_hierarchical", ic::Coding_mode::motion_prediction, 8, 8, true, 32, false},
      {"mp_variable16to8_hierarchical", ic::Coding_mode::motion_prediction, 16, 8, true, 32, false},
      {"mp_variable16to4_translation", ic::Coding_mode::motion_prediction, 16, 4, true, 32, false},
      {"mp_variable16to4_hierarchical", ic::Coding_mode::motion_prediction, 16, 4, true, 32, true}};
  Json results = {{"normal_step", 1.0 / 32}, {"sequences", Json::array()}};
  command_line::write_json(path, results);
  for (const Sequence& s : sequences(shared, false, filter, frames)) {
    std::cerr << "benchmark: motion models on " << s.name << "\n";
    const Sequence_references r(s);
    Json entry = sequence_json(s, r);
    entry["ff_steps"] = frame_by_frame_steps_json(s, r);
    for (const Model& m : models) {
      ic::Encoder_options o;
      o.mode = m.mode;
      o.motion.block_size = m.block;
      o.motion.min_block_size = m.smallest;
      o.motion.hierarchical_search = m.hierarchical;
      o.motion.search_radius = m.radius;
      o.motion.affine_motion = m.affine;
      entry[m.name] = sequence_points_json(m.name, {sequence_point(s, r, o)});
    }
    results["sequences"].push_back(entry);
    command_line::write_json(path, results);
  }
  return 0;
}

// MP with 0 .. 3 B-frames between the reference frames, at steps 1/24, 1/32 and 1/48, on the
// generated and real sequences (`filter`); generated sequences of `frames` frames.
int run_b_frames(const std::string& shared, const std::string& filter, std::size_t frames, const std::string& path) {
  Json results = {{"b_frame_runs", Json::array()}};
  command_line::write_json(path, results);
  for (const Sequence& s : sequences(shared, false, filter, frames)) {
    std::cerr << "benchmark: B-frames on " << s.name << "\n";
    const Sequence_references r(s);
    Json entry = sequence_json(s, r);
    for (std::size_t b = 0; b <= 3; ++b) {
      ic::Encoder_options o;
      o.b_frames = b;
      std::vector<Sequence_point> points;
      for (double step : {1.0 / 24, 1.0 / 32, 1.0 / 48}) {
        o.normal_step = step;
        points.push_back(sequence_point(s, r, o));
      }
      const std::string name = "mp_b" + std::to_string(b);
      entry[name] = sequence_points_json(name, points);
    }
    results["b_frame_runs"].push_back(entry);
    command_line::write_json(path, results);
  }
  return 0;
}

// One B-frame between the reference frames at step 1/32, with affine leaves (the default) and
// with translations only, against 0 B-frames and FF (also at steps 1/24 and 1/48, for the gains
// at equal RMS), on the deforming metaballs and the real sequences (`filter`); generated
// sequences of `frames` frames.
int run_b_frame_motion(const std::string& shared, const std::string& filter, std::size_t frames,
                       const std::string& path) {
  Json results = {{"normal_step", 1.0 / 32}, {"b_frame_motion", Json::array()}};
  command_line::write_json(path, results);
  for (const Sequence& s : sequences(shared, false, filter, frames)) {
    std::cerr << "benchmark: B-frame motion on " << s.name << "\n";
    const Sequence_references r(s);
    Json entry = sequence_json(s, r);
    entry["ff_steps"] = frame_by_frame_steps_json(s, r);
    ic::Encoder_options o;
    entry["mp_b0"] = sequence_points_json("mp_b0", {sequence_point(s, r, o)});
    o.b_frames = 1;
    o.motion.affine_motion = false;
    entry["mp_b1_translation"] = sequence_points_json("mp_b1_translation", {sequence_point(s, r, o)});
    o.motion.affine_motion = true;
    entry["mp_b1"] = sequence_points_json("mp_b1", {sequence_point(s, r, o)});
    results["b_frame_motion"].push_back(entry);
    command_line::write_json(path, results);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("benchmark_isosurface_compression", [&] {
    command_line::Arguments a("benchmark_isosurface_compression", "-o RESULTS.json [--quick] [--dataset TEXT]",
                              "Rate/distortion of the isosurface codec vs Draco and an xz baseline.",
                              {{"quick", "", "smaller analytic grids, no large head; sequences: 8 frames, 129^3"},
                               {"sequences", "", "benchmark time-varying coding (FF vs MP) instead"},
                               {"motion-models", "",
                                "benchmark the motion models (fixed and variable blocks, predictive and "
                                "hierarchical search) at step 1/32 on the --sequence selection instead"},
                               {"b-frames", "", "benchmark MP with 0 .. 3 B-frames instead"},
                               {"b-frame-motion", "",
                                "benchmark one B-frame with affine leaves against translations only at step "
                                "1/32 on the --sequence selection instead"},
                               {"frames", "F",
                                "motion models, B-frames, B-frame motion: frames of the generated sequences "
                                "(default 10)"},
                               {"dataset", "TEXT", "only the static datasets whose name contains TEXT"},
                               {"sequence", "A,B", "only the sequences whose name contains A or B"},
                               {"codec-only", "",
                                "static datasets: no Draco and xz points (they do not depend on the codec; "
                                "make_report.py --peers adds them from an earlier run)"},
                               {"tangential-factor", "F",
                                "static datasets: the codec's tangential factor (default: the encoder's)"},
                               {"shared", "DIR", "shared data directory (default: the build's)"}});
    a.parse(argc, argv);
    if (a.help_requested()) {
      a.print_help(std::cout);
      return 0;
    }
    if (!a.has("o")) throw command_line::Bad_input("benchmark: -o RESULTS.json is required");
    const std::string output = a.get("o");
    if (a.has("sequences") && a.has("dataset"))
      throw command_line::Bad_input("benchmark: --dataset selects static datasets, not sequences");
    if (a.has("b-frames"))
      return run_b_frames(a.get("shared", SHARED_DATA_DIR), a.get("sequence", "129^3"),
                          std::size_t(a.get_int("frames", 10)), output);
    if (a.has("b-frame-motion"))
      return run_b_frame_motion(a.get("shared", SHARED_DATA_DIR), a.get("sequence", "deforming,Enright"),
                                std::size_t(a.get_int("frames", 10)), output);
    if (a.has("motion-models"))
      return run_motion_models(a.get("shared", SHARED_DATA_DIR), a.get("sequence", "deforming,Enright"),
                               std::size_t(a.get_int("frames", 10)), output);
    if (a.has("sequences"))
      return run_sequences(a.get("shared", SHARED_DATA_DIR), a.has("quick"), a.get("sequence", ""), output);
    const double factor = a.get_double("tangential-factor", ic::Encoder_options().tangential_factor);
    Json results = {{"tangential_factor", factor}, {"datasets", Json::array()}};
    command_line::write_json(output, results);
    for (Dataset& d : datasets(a.get("shared", SHARED_DATA_DIR), a.has("quick"), a.get("dataset", ""))) {
      std::cerr << "benchmark: " << d.name << "\n";
      const ic::Scalar_grid& vol = d.volumes[0];
      const ic::Signed_field field(vol, d.isovalue, d.inside);
      const ic::Encoded_frame f = ic::encode_frame(field, d.isovalue, {});
      const ic::Sign_octree tree(f.signs);
      ic::internal::Connectivity_streams unused;
      const std::vector<ic::Cell_key> cells = ic::internal::encode_connectivity(f.signs, tree, unused);
      ic::Triangle_soup ref = ic::internal::contour_cells(f.signs, cells, 1, f.exact_positions);
      ic::to_world(ref, vol.spacing);
      const Reference r(ref);
      const bool hausdorff = ref.points.size() < 200000;
      std::vector<Rate_point> codec, draco, baseline;
      for (double step : {0.25, 1.0 / 8, 1.0 / 16, 1.0 / 32, 1.0 / 64, 1.0 / 128})
        if (step * factor <= 1)  // tangential steps above a voxel are refused
          codec.push_back(codec_point(d, step, factor, r, hausdorff));
      if (!a.has("codec-only")) {
        for (int bits : {8, 9, 10, 11, 12, 13, 14})
          draco.push_back(draco_point(ref, bits, r, hausdorff));
        for (int bits : {2, 3, 4, 5, 6})
          baseline.push_back(xz_point(vol, f.signs, cells, f.exact_positions, bits, r, false));
      }
      results["datasets"].push_back({{"name", d.name},
                                     {"kind", d.kind},
                                     {"dims", {vol.dims[0], vol.dims[1], vol.dims[2]}},
                                     {"isovalue", d.isovalue},
                                     {"vertices", ref.points.size()},
                                     {"triangles", ref.triangles.size()},
                                     {"bbox_diagonal", r.diagonal()},
                                     {"hausdorff_measured", hausdorff},
                                     {"codec", points_json(codec, ref.points.size())},
                                     {"draco", points_json(draco, ref.points.size())},
                                     {"xz_baseline", points_json(baseline, ref.points.size())}});
      command_line::write_json(output, results);
    }
    return 0;
  });
}
