// Maps a synthetic folded surface onto a warped copy of it with the cortical pipeline, carries
// the subject's labels back to the template and prints their Dice overlap with the template's
// own labels, before and after (the manual's example; the surfaces of `match_cortex`'s demo).
#include <CGAL/Cortical_surface_matching/cortical_metrics.h>
#include <CGAL/Cortical_surface_matching/folded_sphere.h>
#include <CGAL/Cortical_surface_matching/match_cortical_surfaces.h>
#include <CGAL/Cortical_surface_matching/transfer_fields.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace CSM = CGAL::Cortical_surface_matching;
namespace SMF = CGAL::Surface_mesh_flows;

Mesh mesh_of(const SMF::Vertex_matrix& V, const SMF::Face_matrix& F) {
  Mesh mesh;
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(Kernel::Point_3(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    mesh.add_face(Mesh::Vertex_index(F(f, 0)), Mesh::Vertex_index(F(f, 1)), Mesh::Vertex_index(F(f, 2)));
  return mesh;
}

int main() {
  // Template: a sphere with 12 grooves and 8 labelled regions (2562 vertices). Subject: a copy
  // rotated by 8 degrees, translated by 3 and warped by a smooth field of amplitude 1.5; vertex
  // i of the subject is where vertex i went, and it keeps its label.
  const CSM::Folded_sphere folded = CSM::make_folded_sphere();
  const SMF::Vertex_matrix subject_positions = CSM::warped(folded.positions, 8, 3, 1.5, 120);
  const std::vector<int>& template_labels = folded.labels;
  const std::vector<int>& subject_labels = folded.labels;
  const Mesh template_surface = mesh_of(folded.positions, folded.faces);
  const Mesh subject = mesh_of(subject_positions, folded.faces);

  const CSM::Cortical_match match = CSM::match_cortical_surfaces(template_surface, subject);
  if (match.failed()) return 2;

  // The subject's labels read at each template vertex's point on the subject; without the
  // registration, at its closest subject point.
  const std::vector<int> registered = CSM::transfer_labels(match.on_subject, subject_labels);
  const std::vector<int> unregistered =
      CSM::transfer_labels(CSM::locate_points(folded.positions, subject_positions, folded.faces), subject_labels);
  const double dice_before = CSM::dice_scores(template_labels, unregistered).mean;
  const double dice_after = CSM::dice_scores(template_labels, registered).mean;
  std::cout << match.iterations << " flow steps, " << match.flattening_seconds + match.matching_seconds +
                                                          match.mapping_seconds << " s\n"
            << "mean vertex error " << (folded.positions - subject_positions).rowwise().norm().mean() << " -> "
            << (match.mapped - subject_positions).rowwise().norm().mean() << "\n"
            << "Dice " << dice_before << " -> " << dice_after << "\n";
  return dice_after > 0.95 && dice_after > dice_before ? 0 : 2;
}
