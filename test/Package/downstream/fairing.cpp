// Implicit fairing of an octahedron through the installed headers: the area must decrease.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/implicit_fairing.h>

#include <iostream>

int main() {
  using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  namespace SMF = CGAL::Surface_mesh_flows;
  Mesh mesh;
  const Mesh::Vertex_index top = mesh.add_vertex(Point(0, 0, 1)), bottom = mesh.add_vertex(Point(0, 0, -1));
  const Mesh::Vertex_index ring[4] = {mesh.add_vertex(Point(1, 0, 0)), mesh.add_vertex(Point(0, 1, 0)),
                                      mesh.add_vertex(Point(-1, 0, 0)), mesh.add_vertex(Point(0, -1, 0))};
  for (int k = 0; k < 4; ++k) {
    mesh.add_face(top, ring[k], ring[(k + 1) % 4]);
    mesh.add_face(bottom, ring[(k + 1) % 4], ring[k]);
  }
  const double before = SMF::Discrete_geometry::from_mesh(mesh).area();
  const SMF::Flow_result result = SMF::implicit_fairing(mesh);
  const double after = SMF::Discrete_geometry::from_mesh(mesh).area();
  if (!result.ok() || !(after < before)) {
    std::cerr << "fairing failed: area " << before << " -> " << after << "\n";
    return 1;
  }
  std::cout << "area decreased: " << before << " -> " << after << "\n";
  return 0;
}
