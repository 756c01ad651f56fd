// SPDX-License-Identifier: LGPL-3.0-or-later
// bench_distance_grid MESH...: the one-sided distances (template to target) on the precomputed
// grid against their exact forms. The target is the mesh, the template its part above the
// centroid (a scan), turned 3 degrees and shifted by 1% of the diagonal. Per form and grid
// spacing: the grid's nodes and build time, the time of one flow step (update, value and
// differential at a new state) exact and on the grid, and the grid's errors at the template
// (value relative to the exact value, differential relative to its largest row). JSON to stdout.
#include <CGAL/Surface_mesh_matching/Pseudo_L2_energy.h>
#include <CGAL/Surface_mesh_matching/Pseudo_hausdorff_energy.h>

#include "Json_report.h"
#include "Mesh_io.h"

#include <chrono>
#include <iostream>
#include <vector>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The faces whose vertices all lie above the centroid along z, moved rigidly.
SMF::Discrete_geometry scan_of(const SMF::Discrete_geometry& target) {
  const SMF::Vertex_matrix& V = target.positions();
  const double z = target.centroid()(2);
  std::vector<int> kept(std::size_t(V.rows()), -1);
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < target.faces().rows(); ++f) {
    const Eigen::RowVector3i face = target.faces().row(f);
    if (V(face(0), 2) > z && V(face(1), 2) > z && V(face(2), 2) > z) faces.push_back(face);
  }
  SMF::Vertex_matrix X(0, 3);
  SMF::Face_matrix F(Eigen::Index(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) {
      int& k = kept[std::size_t(faces[f](c))];
      if (k < 0) {
        X.conservativeResize(X.rows() + 1, 3);
        X.row(k = int(X.rows()) - 1) = V.row(faces[f](c));
      }
      F(Eigen::Index(f), c) = k;
    }
  const Eigen::Matrix3d R = Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Eigen::RowVector3d c = X.colwise().mean();
  const Eigen::RowVector3d shift = 0.01 * target.bounding_box_diagonal() * Eigen::RowVector3d(0.6, 0.8, 0);
  X = ((X.rowwise() - c) * R.transpose()).rowwise() + (c + shift);
  return SMF::Discrete_geometry(X, F);
}

// Seconds per flow step: update, value and differential at `steps` distinct states.
template <class Energy>
double seconds_per_step(const Energy& energy, const SMF::Discrete_geometry& X, int steps) {
  SMF::Discrete_geometry g = X;
  SMF::Vertex_matrix dE;
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    g.set_positions(X.positions().array() + 1e-6 * X.bounding_box_diagonal() * double(k));
    energy.update(g);
    sink += energy.value(g);
    energy.differential(g, dE);
    sink += dE(0, 0);
  }
  const double t = seconds_since(start) / steps;
  volatile double kept = sink;  // the evaluations are not optimized away
  (void)kept;
  return t;
}

template <class Energy>
void compare(const char* name, const SMF::Discrete_geometry& Y, const SMF::Discrete_geometry& X,
             SMM::Distance_options options, const char* neighbourhood, command_line::Json& rows) {
  const int steps = 10;
  const Energy exact(Y, X, options, SMM::Distance_sides::template_to_target);
  const double exact_step = seconds_per_step(exact, X, steps);
  SMF::Vertex_matrix d_exact, d_grid;
  exact.differential(X, d_exact);
  const double value = exact.value(X);
  for (double spacing : {1.0, 0.5, 0.25}) {
    options.precomputed_grid = true;
    options.grid_spacing = spacing;
    const auto start = std::chrono::steady_clock::now();
    const Energy grid(Y, X, options, SMM::Distance_sides::template_to_target);
    const double build = seconds_since(start);
    const double grid_step = seconds_per_step(grid, X, steps);
    grid.differential(X, d_grid);
    rows.push_back({{"distance", name},
                    {"neighbourhood", neighbourhood},
                    {"template_vertices", X.number_of_vertices()},
                    {"target_vertices", Y.number_of_vertices()},
                    {"alpha", options.alpha},
                    {"epsilon", options.epsilon},
                    {"grid_spacing", spacing},
                    {"grid_nodes", grid.correspondence().grid_nodes()},
                    {"grid_build_seconds", build},
                    {"exact_step_seconds", exact_step},
                    {"grid_step_seconds", grid_step},
                    {"speedup", exact_step / grid_step},
                    {"value_error", std::abs(grid.value(X) - value) / std::abs(value)},
                    {"differential_error",
                     (d_grid - d_exact).rowwise().norm().maxCoeff() / d_exact.rowwise().norm().maxCoeff()}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths(argv + 1, argv + argc);
  if (paths.empty()) paths = {std::string(CGAL_SAMPLE_MESH_DIR) + "/elephant.off"};
  command_line::Json rows = command_line::Json::array();
  for (const std::string& path : paths) {
    const SMF::Discrete_geometry Y = SMF::Discrete_geometry::from_mesh(command_line::read_mesh(path));
    const SMF::Discrete_geometry X = scan_of(Y);
    for (double epsilon : {0.01, 0.002}) {  // the matcher's second and last stages
      SMM::Distance_options options;
      options.epsilon = epsilon;
      if (double(X.number_of_vertices()) * double(Y.number_of_vertices()) <= 2e7)
        compare<SMM::Pseudo_L2_energy>("l2-one-sided", Y, X, options, "all_pairs", rows);
      options.neighbourhood = SMM::Neighbourhood::nearest;
      options.neighbourhood_limit = 16;  // as the matcher
      compare<SMM::Pseudo_L2_energy>("l2-one-sided", Y, X, options, "nearest", rows);
      compare<SMM::Pseudo_hausdorff_energy>("hausdorff-one-sided", Y, X, options, "nearest", rows);
    }
  }
  std::cout << command_line::json_text(rows);
}
