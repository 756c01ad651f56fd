// Smooths a closed mesh by implicit fairing with local volume control (the README's example);
// exits non-zero unless the area fell and the enclosed volume stayed within 1%.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/implicit_fairing.h>

#include <cmath>
#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMF = CGAL::Surface_mesh_flows;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: implicit_fairing_example INPUT OUTPUT\n";
    return 1;
  }
  Mesh mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], mesh)) return 1;
  const double volume_before = PMP::volume(mesh);
  SMF::Fairing_options options;
  options.time_step = 1e-4;       // relative to the surface area
  options.volume_control = 1e-6;  // lambda: 1 = plain implicit fairing, -> 0 keeps the volume
  const SMF::Flow_result result =
      SMF::implicit_fairing(mesh, options, CGAL::parameters::number_of_iterations(10));
  const double volume_change = std::abs(PMP::volume(mesh) / volume_before - 1);
  std::cout << SMF::to_string(result.status) << " after " << result.iterations << " steps, area "
            << result.initial_energy << " -> " << result.final_energy << ", volume changed by "
            << 100 * volume_change << "%\n";
  const bool kept = result.ok() && result.final_energy < result.initial_energy && volume_change < 0.01;
  return kept && CGAL::IO::write_polygon_mesh(argv[2], mesh) ? 0 : 2;
}
