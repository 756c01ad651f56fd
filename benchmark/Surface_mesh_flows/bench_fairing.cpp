// SPDX-License-Identifier: LGPL-3.0-or-later
// Fairing benchmark: plain implicit fairing, volume-controlled implicit fairing (SPEC 2.6) and
// CGAL's smooth_shape, each tuned to the same smoothness on noisy copies of CGAL's sample
// meshes. For each method: volume and area change, symmetric Hausdorff distance to the
// noise-free mesh, time. Then the cost of fair_mesh's defaults (10 steps of 1e-4) on the clean
// meshes, volume-controlled against plain. Writes JSON (see doc/Surface_mesh_flows/benchmark.md).

#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"
#include "Mesh_noise.h"

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_flows/implicit_fairing.h>

#include <cmath>
#include <ctime>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMF = CGAL::Surface_mesh_flows;
using command_line::Json;
using command_line::Surface_mesh;

struct Shape_measures {
  double area = 0;
  double volume = 0;
  // Integral of |H| over sqrt(4 pi A): the area-weighted mean |H| made scale-invariant (1 on
  // a round sphere), so that a mesh that merely shrinks does not count as rougher.
  double roughness = 0;
  // Smallest vertex area over the mean vertex area: near 0 when the flow collapses faces.
  double smallest_relative_vertex_area = 0;
};

// Below this, a smoothed mesh counts as degenerate: its cotangent weights and curvatures are
// meaningless (CGAL's camel.off, whose smallest vertex area is 5e-4 of the mean, gets there
// under both fairing variants; see benchmark.md).
constexpr double degenerate_vertex_area = 1e-6;

Shape_measures measure(const Surface_mesh& mesh) {
  const SMF::Discrete_geometry g = SMF::Discrete_geometry::from_mesh(mesh);
  const double integrated_abs_H =
      0.5 * (g.mass().array() * g.mean_curvature_normal().rowwise().norm().array()).sum();
  return {g.area(), g.volume(), integrated_abs_H / std::sqrt(4 * CGAL_PI * g.area()),
          g.mass().minCoeff() * g.number_of_vertices() / g.area()};
}

double bounding_box_diagonal(const Surface_mesh& mesh) {
  const CGAL::Bbox_3 b = PMP::bbox(mesh);
  return std::sqrt(std::pow(b.xmax() - b.xmin(), 2) + std::pow(b.ymax() - b.ymin(), 2) +
                   std::pow(b.zmax() - b.zmin(), 2));
}

double percent_change(double value, double reference) {
  return 100 * (value - reference) / reference;
}

// A smoothing method: smooths `mesh` in place by `iterations` steps of `time_step` (relative to
// the surface area of the input); false when it reports a failure.
struct Method {
  std::string name;
  std::function<bool(Surface_mesh& mesh, double time_step, int iterations)> run;
};

std::vector<Method> methods() {
  auto plain_fairing = [](Surface_mesh& mesh, double time_step, int iterations) {
    SMF::Fairing_options options;
    options.time_step = time_step;
    return SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(iterations))
        .ok();
  };
  auto volume_controlled_fairing = [](Surface_mesh& mesh, double time_step, int iterations) {
    SMF::Fairing_options options;
    options.time_step = time_step;
    options.volume_control = 1e-6;
    return SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(iterations))
        .ok();
  };
  // smooth_shape's time is absolute (a squared length), scaled here like implicit_fairing's;
  // it reports no failure.
  auto smooth_shape = [](Surface_mesh& mesh, double time_step, int iterations) {
    PMP::smooth_shape(mesh, time_step * PMP::area(mesh),
                      CGAL::parameters::number_of_iterations(static_cast<unsigned>(iterations)));
    return true;
  };
  return {{"implicit_fairing", plain_fairing},
          {"volume_controlled_fairing", volume_controlled_fairing},
          {"smooth_shape", smooth_shape}};
}

struct Run {
  Surface_mesh mesh;
  double time_step = 0;
  double seconds = 0;      // wall clock
  double cpu_seconds = 0;  // of this process: steadier than wall clock on a loaded machine
  bool ok = false;
  Shape_measures shape;
  int evaluations = 0;  // runs spent finding the time step
  int failures = 0;     // of which failed or degenerated the mesh
};

// Finds the time step at which `iterations` steps of `method` bring the roughness to `target`:
// from `initial_step`, brackets the target (factor 2, then 4), then regula falsi (Illinois) on
// log roughness against log time step, until within `tolerance` (relative) or out of budget.
// Returns the run closest to the target.
Run calibrate(const Method& method, const Surface_mesh& noisy, int iterations, double target,
              double tolerance, double initial_step, bool verbose) {
  const int budget = 14;
  Run best;
  double best_error = std::numeric_limits<double>::infinity();
  auto evaluate = [&](double log_step) {
    Run run;
    run.mesh = noisy;
    run.time_step = std::exp(log_step);
    command_line::Stopwatch clock;
    const std::clock_t cpu_start = std::clock();
    try {
      run.ok = method.run(run.mesh, run.time_step, iterations);
      run.shape = measure(run.mesh);
      if (run.shape.smallest_relative_vertex_area < degenerate_vertex_area) run.ok = false;
    } catch (const SMF::Invalid_input&) {
      run.ok = false;  // the smoothed mesh has a zero-area face
    }
    if (!run.ok) ++best.failures;
    run.seconds = clock.seconds();
    run.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    ++best.evaluations;
    if (verbose)
      std::cerr << "    " << method.name << " step " << run.time_step << ": "
                << (run.ok ? "roughness " + std::to_string(run.shape.roughness) : "failed") << ", "
                << run.seconds << " s\n";
    // > 0: not smooth enough; a failed run counts as a step too large.
    const double residual = run.ok ? std::log(run.shape.roughness / target) : -1;
    if (run.ok && std::abs(residual) < best_error) {
      best_error = std::abs(residual);
      run.evaluations = best.evaluations;
      run.failures = best.failures;
      best = std::move(run);
    }
    return residual;
  };
  const double log_tolerance = std::log1p(tolerance);
  const double max_log_step = std::log(1.0);
  double a = std::log(initial_step), fa = evaluate(a);
  if (std::abs(fa) <= log_tolerance) return best;
  double b = a + (fa > 0 ? 1 : -1) * std::log(2.0), fb = evaluate(b);
  while (fa * fb > 0 && std::abs(fb) > log_tolerance) {
    if (best.evaluations >= budget || b > max_log_step) return best;  // out of reach
    a = b;
    fa = fb;
    b += (fb > 0 ? 1 : -1) * std::log(4.0);
    fb = evaluate(b);
  }
  for (int side = 0; best_error > log_tolerance && best.evaluations < budget;) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = evaluate(c);
    if (fc * fb < 0) {
      a = b;
      fa = fb;
      side = 0;
    } else if (++side >= 2) {
      fa /= 2;  // Illinois: keeps a stale end from stalling the interpolation
    }
    b = c;
    fb = fc;
  }
  return best;
}

std::string sample_mesh_path(const std::string& name) {
  return name.find('/') != std::string::npos ? name : std::string(CGAL_SAMPLE_MESH_DIR) + "/" + name + ".off";
}

// The cost of `implicit_fairing()` at fair_mesh's defaults (10 steps of 1e-4) on the clean mesh,
// plain and volume-controlled, with CGAL's smooth_shape over the same time as the peer: what a
// user trying the tool on a mesh pays. JSON objects, one per mesh.
Json cost_at_defaults(const std::vector<std::string>& names) {
  Json costs = Json::array();
  for (const std::string& name : names) {
    const Surface_mesh clean = command_line::read_mesh(sample_mesh_path(name));
    if (!CGAL::is_closed(clean)) throw command_line::Bad_input(name + ": needs a closed mesh");
    Json json = {{"name", name}, {"vertices", num_vertices(clean)}};
    double plain_cpu = 0;
    for (double lambda : {1.0, 1e-6}) {
      Surface_mesh mesh = clean;
      SMF::Fairing_options options;
      options.volume_control = lambda;
      const std::clock_t start = std::clock();
      const SMF::Flow_result r = SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(10));
      const double cpu = double(std::clock() - start) / CLOCKS_PER_SEC;
      if (lambda == 1) plain_cpu = cpu;
      std::cerr << name << (lambda == 1 ? " plain" : " volume-controlled") << ": " << SMF::to_string(r.status)
                << " after " << r.iterations << " steps, " << cpu << " s cpu\n";
      json[lambda == 1 ? "plain" : "volume_controlled"] = {{"status", SMF::to_string(r.status)},
                                                          {"iterations", r.iterations},
                                                          {"rejected_steps", r.rejected_steps},
                                                          {"cpu_seconds", cpu}};
      if (lambda < 1) json["volume_controlled_vs_plain"] = cpu / plain_cpu;
    }
    Surface_mesh mesh = clean;
    const std::clock_t start = std::clock();
    PMP::smooth_shape(mesh, 1e-4 * PMP::area(mesh), CGAL::parameters::number_of_iterations(10u));
    json["smooth_shape_cpu_seconds"] = double(std::clock() - start) / CLOCKS_PER_SEC;
    costs.push_back(json);
  }
  return costs;
}

}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("bench_fairing", [&] {
    command_line::Arguments args(
        "bench_fairing", "[MESH...] [-o FILE.json]",
        "Compares plain and volume-controlled implicit fairing with CGAL's smooth_shape at equal\n"
        "smoothness on noisy copies of closed meshes (names in CGAL's sample mesh directory or\n"
        "paths). Default meshes: homer elephant fandisk bull.",
        {{"noise", "SIGMA", "normal noise, relative to the bounding-box diagonal (0.003)"},
         {"seed", "N", "noise seed (1)"},
         {"iterations", "N", "steps of every method (10)"},
         {"target", "F", "target roughness as a fraction of the noise-free mesh's; repeatable (1, 0.8)"},
         {"tolerance", "T", "relative tolerance on the target roughness (0.01)"},
         {"hausdorff-error", "E", "error bound of the Hausdorff distance, relative (1e-4)"},
         {"defaults-meshes", "LIST", "comma-separated closed meshes whose cost at fair_mesh's defaults is\n"
                                     "measured (homer,elephant,fandisk,bull,camel,man,armadillo; 'none')"},
         {"verbose", "", "print every run of the time-step search"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return 0;
    }
    const double noise = args.get_double("noise", 0.003);
    const unsigned seed = static_cast<unsigned>(args.get_int("seed", 1));
    const int iterations = static_cast<int>(args.get_int("iterations", 10));
    const double tolerance = args.get_double("tolerance", 0.01);
    const double hausdorff_error = args.get_double("hausdorff-error", 1e-4);
    const bool verbose = args.has("verbose");
    std::vector<double> levels;
    for (const std::string& s : args.all("target")) levels.push_back(args.to_double(s, "--target"));
    if (levels.empty()) levels = {1.0, 0.8};
    for (double f : levels)
      if (!(f > 0)) throw command_line::Bad_input("bench_fairing: --target must be positive");
    if (iterations < 1 || !(noise > 0) || !(tolerance > 0) || !(hausdorff_error > 0))
      throw command_line::Bad_input("bench_fairing: iterations, noise, tolerance and error bound must be positive");
    std::vector<std::string> names = args.positional();
    if (names.empty()) names = {"homer", "elephant", "fandisk", "bull"};
    const std::vector<Method> all = methods();

    Json json = {{"settings",
                  {{"noise", noise},
                   {"seed", seed},
                   {"iterations", iterations},
                   {"tolerance", tolerance},
                   {"hausdorff_error_bound", hausdorff_error},
                   {"volume_control_lambda", 1e-6},
                   {"roughness", "integral of |H| / sqrt(4 pi area), |H| = |M^-1 L_d X| / 2"},
                   {"target", "roughness_fraction times the roughness of the noise-free mesh"},
                   {"time_step", "relative to the area of the noisy mesh"},
                   {"hausdorff", "symmetric, to the noise-free mesh, relative to its bounding-box diagonal"}}},
                 {"meshes", Json::array()}};
    for (const std::string& name : names) {
      const std::string path = sample_mesh_path(name);
      const Surface_mesh clean = command_line::read_mesh(path);
      if (!CGAL::is_closed(clean) || !CGAL::is_triangle_mesh(clean))
        throw command_line::Bad_input(path + ": needs a closed triangle mesh");
      Surface_mesh noisy = clean;
      command_line::add_normal_noise(noisy, noise, seed);
      const double diagonal = bounding_box_diagonal(clean);
      auto hausdorff = [&](const Surface_mesh& mesh) {
        return PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                   mesh, clean, hausdorff_error * diagonal) /
               diagonal;
      };
      const Shape_measures clean_shape = measure(clean), noisy_shape = measure(noisy);
      std::cerr << name << ": " << num_vertices(clean) << " vertices, roughness clean "
                << clean_shape.roughness << ", noisy " << noisy_shape.roughness << "\n";
      Json mesh_json = {{"name", name},
                        {"vertices", num_vertices(clean)},
                        {"roughness_clean", clean_shape.roughness},
                        {"roughness_noisy", noisy_shape.roughness},
                        {"noisy_volume_change_vs_clean_percent", percent_change(noisy_shape.volume, clean_shape.volume)},
                        {"noisy_area_change_vs_clean_percent", percent_change(noisy_shape.area, clean_shape.area)},
                        {"noisy_hausdorff_to_clean", hausdorff(noisy)},
                        {"levels", Json::array()}};
      std::vector<double> previous_steps(all.size());
      for (std::size_t l = 0; l < levels.size(); ++l) {
        const double target = levels[l] * clean_shape.roughness;
        std::cerr << " target " << target << " (" << levels[l] << " x clean)\n";
        // Start each search from a step known to be close: plain fairing's at this level
        // (smooth_shape's time unit is 4 times implicit_fairing's), or this method's at the
        // previous level.
        std::vector<Run> runs;
        for (std::size_t k = 0; k < all.size(); ++k) {
          double guess = l ? previous_steps[k] : k ? runs.front().time_step : 1e-5;
          if (l == 0 && all[k].name == "smooth_shape") guess /= 4;
          runs.push_back(calibrate(all[k], noisy, iterations, target, tolerance, guess, verbose));
          previous_steps[k] = runs.back().time_step;
        }
        const double reference_cpu_seconds = runs.back().cpu_seconds;  // smooth_shape
        Json methods = Json::array();
        for (std::size_t k = 0; k < all.size(); ++k) {
          const Run& run = runs[k];
          const bool reached = run.ok && std::abs(run.shape.roughness / target - 1) <= tolerance;
          const double distance = run.ok ? hausdorff(run.mesh) : NAN;
          std::cerr << "  " << std::left << std::setw(26) << all[k].name << " step "
                    << run.time_step << (reached ? "" : " (target not reached)") << ", volume "
                    << percent_change(run.shape.volume, noisy_shape.volume) << " %, Hausdorff "
                    << distance << ", " << run.cpu_seconds << " s cpu\n";
          methods.push_back({{"method", all[k].name},
                             {"target_reached", reached},
                             {"time_step", run.time_step},
                             {"calibration_runs", run.evaluations},
                             {"calibration_failures", run.failures},
                             {"roughness", run.shape.roughness},
                             {"volume_change_percent", percent_change(run.shape.volume, noisy_shape.volume)},
                             {"volume_change_vs_clean_percent", percent_change(run.shape.volume, clean_shape.volume)},
                             {"area_change_percent", percent_change(run.shape.area, noisy_shape.area)},
                             {"area_change_vs_clean_percent", percent_change(run.shape.area, clean_shape.area)},
                             {"hausdorff_to_clean", distance},
                             {"seconds", run.seconds},
                             {"cpu_seconds", run.cpu_seconds},
                             {"cpu_seconds_vs_smooth_shape", run.cpu_seconds / reference_cpu_seconds}});
        }
        mesh_json["levels"].push_back(
            {{"roughness_fraction", levels[l]}, {"roughness_target", target}, {"methods", methods}});
      }
      json["meshes"].push_back(mesh_json);
    }
    std::vector<std::string> defaults_meshes;
    std::istringstream list(args.get("defaults-meshes", "homer,elephant,fandisk,bull,camel,man,armadillo"));
    for (std::string name; std::getline(list, name, ',');)
      if (!name.empty() && name != "none") defaults_meshes.push_back(name);
    json["cost_at_defaults"] = cost_at_defaults(defaults_meshes);

    const std::string output = args.get("o");
    if (output.empty()) {
      std::cout << command_line::json_text(json);
    } else {
      command_line::write_json(output, json);
    }
    return 0;
  });
}
