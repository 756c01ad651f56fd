// The flows' self-intersection guard against Polygon_mesh_processing's whole-mesh tests, on
// CGAL's sample meshes: seconds of does_self_intersect and self_intersections, of building the
// guard, and of one guard check at positions moved by a tenth of a mean edge length (its
// candidate list kept) and turned by 5 degrees (rebuilt). Best of three of each.
//   bench_self_intersection_guard [-o results.json] [--mesh FILE]...
#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace SMF = CGAL::Surface_mesh_flows;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {
template <class F>
double best_of_three(F&& f) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    const auto t = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count());
  }
  return best;
}

double mean_edge_length(const SMF::Vertex_matrix& X, const SMF::Face_matrix& F) {
  double sum = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (X.row(F(f, k)) - X.row(F(f, (k + 1) % 3))).norm();
  return sum / double(3 * F.rows());
}

// X moved along random unit directions by `length`.
SMF::Vertex_matrix moved(const SMF::Vertex_matrix& X, double length, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0, 1);
  SMF::Vertex_matrix Y = X;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    Eigen::RowVector3d d(normal(random), normal(random), normal(random));
    Y.row(i) += length * d.normalized();
  }
  return Y;
}
}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("bench_self_intersection_guard", [&] {
    command_line::Arguments args(
        "bench_self_intersection_guard", "[-o results.json] [--mesh FILE]...",
        "Times the flows' self-intersection guard against Polygon_mesh_processing's tests.",
        {{"o", "FILE", "write the JSON results there (default: standard output only)"},
         {"mesh", "FILE", "time this mesh (repeatable; default: CGAL's hand, bull, camel, man, armadillo)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return 0;
    }
    std::vector<std::string> meshes = args.all("mesh");
    if (meshes.empty())
      for (const char* name : {"hand", "bull", "camel", "man", "armadillo"})
        meshes.push_back(std::string(CGAL_SAMPLE_MESH_DIR) + "/" + name + ".off");
    command_line::Json rows = command_line::Json::array();
    for (const std::string& path : meshes) {
      const command_line::Surface_mesh mesh = command_line::read_mesh(path);
      const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(mesh);
      const SMF::Vertex_matrix& X = g.positions();
      const double h = mean_edge_length(X, g.faces());
      std::size_t pmp_pairs = 0;
      const double pmp_any = best_of_three([&] { (void)PMP::does_self_intersect(mesh); });
      const double pmp_all = best_of_three([&] {
        std::vector<std::pair<command_line::Surface_mesh::Face_index, command_line::Surface_mesh::Face_index>> pairs;
        PMP::self_intersections(mesh, std::back_inserter(pairs));
        pmp_pairs = pairs.size();
      });
      std::size_t guard_pairs = 0;
      const double build = best_of_three([&] {
        SMF::internal::Self_intersection_guard guard(X, g.faces());
        guard_pairs = guard.initial_intersections();
      });
      SMF::internal::Self_intersection_guard guard(X, g.faces());
      const SMF::Vertex_matrix near = moved(X, 0.1 * h, 1);
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::RowVector3d centre = X.colwise().mean();
      const SMF::Vertex_matrix far = ((X.rowwise() - centre) * turn.transpose()).rowwise() + centre;
      const double check_kept = best_of_three([&] { (void)guard.creates_new_intersection(near); });
      const double check_rebuilt = best_of_three([&] {
        (void)guard.creates_new_intersection(far);
        (void)guard.creates_new_intersection(X);  // so that the next far check rebuilds again
      }) / 2;
      command_line::Json row = {
          {"mesh", path.substr(path.find_last_of('/') + 1)},
          {"faces", g.faces().rows()},
          {"intersecting_pairs_pmp", pmp_pairs},
          {"intersecting_pairs_guard", guard_pairs},
          {"pmp_does_self_intersect_seconds", pmp_any},
          {"pmp_self_intersections_seconds", pmp_all},
          {"guard_build_seconds", build},
          {"guard_check_seconds", check_kept},
          {"guard_check_rebuilding_seconds", check_rebuilt},
          {"check_over_does_self_intersect", check_kept / pmp_any}};
      std::cout << row.dump() << std::endl;
      rows.push_back(row);
    }
    const command_line::Json results = {{"benchmark", "self_intersection_guard"}, {"meshes", rows}};
    if (const std::string out = args.get("o"); !out.empty()) command_line::write_json(out, results);
    return 0;
  });
}
