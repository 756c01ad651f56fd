// SPDX-License-Identifier: LGPL-3.0-or-later
// Mesh reading benchmark: the tools' command_line::read_mesh (polygon soup, repair with the
// vertex indexing kept, mesh) against CGAL's IO::read_polygon_mesh, which reads a clean file
// straight into a mesh and refuses a repaired one, on an OFF copy of each mesh; read_mesh on a
// copy with one face reversed; the repair alone and with the self-intersection count the
// tools leave out. Best of N runs each. Writes JSON (doc/Robustness.md, results/mesh_reading.json).

#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"

#include <CGAL/Deformable_shape_analysis/IO/repair_triangle_soup.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

namespace dsa = CGAL::Deformable_shape_analysis::IO;

template <class F>
double best_seconds(int runs, F f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < runs; ++r) {
    command_line::Stopwatch clock;
    f();
    best = std::min(best, clock.seconds());
  }
  return best;
}

/// The repair's seconds on the soup of `path`, with or without the self-intersection count.
double repair_seconds(const std::string& path, int runs, bool count_self_intersections) {
  std::vector<dsa::Soup_point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(path, points, polygons)) throw command_line::Bad_input(path + ": cannot be read");
  std::vector<dsa::Soup_triangle> triangles;
  for (const auto& p : polygons) triangles.push_back({{p.at(0), p.at(1), p.at(2)}});
  dsa::Repair_options options;
  options.orient_outward = false;
  options.count_self_intersections = count_self_intersections;
  return best_seconds(runs, [&] {
    std::vector<dsa::Soup_point> p = points;
    std::vector<dsa::Soup_triangle> t = triangles;
    dsa::repair_triangle_soup(p, t, options, path);
  });
}

}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("bench_mesh_reading", [&] {
    command_line::Arguments args(
        "bench_mesh_reading", "[MESH...] [-o FILE.json]",
        "Times the tools' mesh reading (read_mesh: soup, repair, mesh) against CGAL's\n"
        "IO::read_polygon_mesh on meshes of CGAL's sample directory (names) or paths, and on a\n"
        "copy of each with one face reversed (which CGAL refuses). Default: armadillo elephant.",
        {{"runs", "N", "runs per measurement; the best is kept (7)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return 0;
    }
    const int runs = static_cast<int>(args.get_int("runs", 7));
    if (runs < 1) throw command_line::Bad_input("bench_mesh_reading: --runs must be at least 1");
    std::vector<std::string> names = args.positional();
    if (names.empty()) names = {"armadillo", "elephant"};

    command_line::Json json = {{"settings", {{"runs", runs}, {"seconds", "best of the runs, wall clock"}}},
                               {"meshes", command_line::Json::array()}};
    for (std::size_t m = 0; m < names.size(); ++m) {
      const std::string& name = names[m];
      const std::string path =
          name.find('/') != std::string::npos ? name : std::string(CGAL_SAMPLE_MESH_DIR) + "/" + name + ".off";
      const command_line::Surface_mesh mesh = command_line::read_mesh(path);
      // Two OFF copies written alike (17 digits), the second with face 0 reversed.
      const auto copy = [&](const std::string& suffix, bool reverse_first) {
        const std::string file =
            (std::filesystem::temp_directory_path() / ("bench_mesh_reading_" + std::to_string(m) + suffix)).string();
        std::ofstream out(file);
        out.precision(17);
        out << "OFF\n" << num_vertices(mesh) << " " << num_faces(mesh) << " 0\n";
        for (auto v : mesh.vertices()) out << mesh.point(v) << "\n";
        bool first = reverse_first;
        for (auto f : mesh.faces()) {
          std::vector<std::size_t> face;
          for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) face.push_back(std::size_t(v));
          if (first) std::reverse(face.begin(), face.end());
          first = false;
          out << face.size();
          for (std::size_t v : face) out << " " << v;
          out << "\n";
        }
        return file;
      };
      const std::string clean = copy(".off", false), reversed = copy("_reversed.off", true);
      const double cgal = best_seconds(runs, [&] {
        command_line::Surface_mesh m;
        if (!CGAL::IO::read_polygon_mesh(clean, m)) throw command_line::Bad_input(path + ": CGAL cannot read it");
      });
      const double ours = best_seconds(runs, [&] { command_line::read_mesh(clean); });
      std::streambuf* saved = std::cerr.rdbuf(nullptr);  // one warning per run
      const double ours_reversed = best_seconds(runs, [&] { command_line::read_mesh(reversed); });
      std::cerr.rdbuf(saved);
      const double repair = repair_seconds(clean, runs, false), repair_counting = repair_seconds(clean, runs, true);
      std::filesystem::remove(clean);
      std::filesystem::remove(reversed);
      std::cerr << name << ": CGAL " << cgal << " s, read_mesh " << ours << " s (one face reversed: " << ours_reversed
                << " s), repair " << repair << " s, with self-intersections " << repair_counting << " s\n";
      json["meshes"].push_back({{"name", name},
                                {"vertices", num_vertices(mesh)},
                                {"faces", num_faces(mesh)},
                                {"cgal_read_polygon_mesh_seconds", cgal},
                                {"read_mesh_seconds", ours},
                                {"read_mesh_vs_cgal", ours / cgal},
                                {"read_mesh_one_face_reversed_seconds", ours_reversed},
                                {"repair_seconds", repair},
                                {"repair_with_self_intersections_seconds", repair_counting}});
    }
    const std::string output = args.get("o");
    if (output.empty()) {
      std::cout << command_line::json_text(json);
    } else {
      command_line::write_json(output, json);
    }
    return 0;
  });
}
