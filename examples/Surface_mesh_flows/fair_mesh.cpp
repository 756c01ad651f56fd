// fair_mesh: implicit fairing of a triangle mesh, optionally with local volume control.
#include <CGAL/Surface_mesh_flows/implicit_fairing.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>

#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"
#include "Mesh_noise.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace SMF = CGAL::Surface_mesh_flows;
using namespace command_line;

namespace {

struct Fairing_report {
  std::string input;
  std::size_t vertices = 0;
  SMF::Fairing_options options;
  int iterations_requested = 0;
  SMF::Flow_result result;
  double volume_before = 0, volume_after = 0, area_before = 0, area_after = 0, seconds = 0;
  bool closed = true;
  bool self_intersection_tests = true;
  std::size_t self_intersections_created = 0;  // face pairs intersecting after, not before

  // The JSON report; an open mesh encloses no volume, so its volume fields are null (as is the
  // volume change of a closed mesh of zero volume, not finite).
  Json json() const {
    auto volume = [&](double v) { return closed ? Json(v) : Json(); };
    const Json report = {
        {"input", input},
        {"vertices", vertices},
        {"time_step", options.time_step},
        {"volume_control", options.volume_control},
        {"higher_order", options.higher_order},
        {"iterations_requested", iterations_requested},
        {"iterations", result.iterations},
        {"rejected_steps", result.rejected_steps},
        {"status", SMF::to_string(result.status)},
        {"closed", closed},
        {"boundary", closed ? "none" : options.keep_boundary ? "kept" : "free"},
        {"volume_before", volume(volume_before)},
        {"volume_after", volume(volume_after)},
        {"volume_change_percent", volume(100 * (volume_after - volume_before) / volume_before)},
        {"area_before", area_before},
        {"area_after", area_after},
        {"self_intersection_tests", self_intersection_tests ? "on" : "off"},
        {"self_intersections_created", self_intersections_created},
        {"seconds", seconds}};
    return report;
  }
};

Fairing_report fair(Surface_mesh& mesh, const std::string& name, const SMF::Fairing_options& options,
                    int iterations, bool quiet, bool self_intersection_tests) {
  using Guard = SMF::internal::Self_intersection_guard;
  Fairing_report report;
  report.self_intersection_tests = self_intersection_tests;
  report.input = name;
  report.options = options;
  report.iterations_requested = iterations;
  report.vertices = num_vertices(mesh);
  SMF::Discrete_geometry before = SMF::Discrete_geometry::from_mesh(mesh);
  report.closed = before.is_closed();
  report.volume_before = before.volume();
  report.area_before = before.area();
  const std::vector<Guard::Face_pair> intersecting_before = Guard::intersecting_pairs(before.positions(), before.faces());
  Progress_bar bar("fairing", quiet);
  Stopwatch clock;
  report.result = SMF::implicit_fairing(
      mesh, options,
      CGAL::parameters::number_of_iterations(iterations).visitor([&](const SMF::Flow_step& s) {
        std::ostringstream text;
        text << "area " << std::setprecision(6) << s.energy;
        bar.update(double(s.iteration) / iterations, text.str());
        return true;
      }).do_self_intersection_tests(self_intersection_tests));
  report.seconds = clock.seconds();
  bar.finish();
  SMF::Discrete_geometry after = SMF::Discrete_geometry::from_mesh(mesh);
  report.volume_after = after.volume();
  report.area_after = after.area();
  report.self_intersections_created = Guard::created_pairs(after.positions(), after.faces(), intersecting_before).size();
  return report;
}

int run_demo(bool quiet) {
  const std::string path = std::string(CGAL_SAMPLE_MESH_DIR) + "/homer.off";
  Surface_mesh clean = read_mesh(path);
  std::cout << "Demo: CGAL's homer.off (" << num_vertices(clean)
            << " vertices) with normal noise of 0.2% of the diagonal, 10 implicit fairing steps\n"
               "of 1e-4 (relative to the area): plain, then with local volume control.\n\n";
  Surface_mesh noisy = clean;
  add_normal_noise(noisy, 0.002, 1);
  for (double lambda : {1.0, 1e-6}) {
    Surface_mesh mesh = noisy;
    SMF::Fairing_options options;
    options.volume_control = lambda;
    const Fairing_report report = fair(mesh, path, options, 10, quiet, true);
    std::cout << (lambda == 1 ? "plain implicit fairing:" : "volume-controlled fairing (lambda 1e-6):")
              << "\n" << json_text(report.json()) << "\n";
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  return run_tool("fair_mesh", [&] {
    Arguments args(
        "fair_mesh", "INPUT -o OUT [options]   (no arguments: run the built-in demo)",
        "Implicit fairing (the implicit flow of the surface area) of a triangle mesh, optionally\n"
        "with local volume control. Reads and writes OFF, OBJ, PLY, STL, ...",
        {{"time-step", "T", "step relative to the surface area (default 1e-4)"},
         {"iterations", "N", "number of implicit steps (default 10)"},
         {"volume-control", "LAMBDA", "in (0,1]; 1 = plain fairing (default), 1e-6 keeps volume"},
         {"higher-order", "MU", "weight of the higher-order term relative to area^2 (default 0)"},
         {"free-boundary", "", "open meshes: let the boundary move (default: kept in place)"},
         {"allow-self-intersections", "", "do not test the steps for self-intersections (by default a step that makes\n"
                                          "                              faces intersect that did not is shortened; exact predicates)"},
         {"report", "FILE", "write a JSON report (volumes, areas, seconds, status)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return int(exit_ok);
    }
    if (args.positional().empty() && !args.has("o")) return run_demo(args.has("quiet"));
    if (args.positional().size() != 1) throw Bad_input("fair_mesh: expected one INPUT mesh (see --help)");
    if (!args.has("o")) throw Bad_input("fair_mesh: missing -o OUT");
    const std::string input = args.positional()[0];

    SMF::Fairing_options options;
    options.time_step = args.get_double("time-step", options.time_step);
    options.volume_control = args.get_double("volume-control", options.volume_control);
    options.higher_order = args.get_double("higher-order", options.higher_order);
    options.keep_boundary = !args.has("free-boundary");
    const long iterations = args.get_int("iterations", 10);
    if (iterations < 1 || iterations > 1000000) throw Bad_input("fair_mesh: --iterations must be in [1, 1e6]");

    Surface_mesh mesh = read_mesh(input);
    Fairing_report report;
    try {
      report = fair(mesh, input, options, int(iterations), args.has("quiet"), !args.has("allow-self-intersections"));
    } catch (const SMF::Invalid_input& e) {
      throw Bad_input(input + ": " + e.what());
    }
    if (report.result.status == SMF::Flow_status::stalled)
      std::cerr << "warning: fair_mesh: the fairing stalled after " << report.result.iterations << " of "
                << iterations << " steps (no shortened step kept every face from collapsing); OUT is the "
                   "last accepted state\n";
    else if (!report.result.ok())
      throw Failure("fair_mesh: the flow failed (" + std::string(SMF::to_string(report.result.status)) + ")");
    write_mesh(args.get("o"), mesh);
    if (args.has("report")) write_json(args.get("report"), report.json());
    std::cout << json_text(report.json());
    return int(exit_ok);
  });
}
