// Matches a mesh onto a copy bent at two joints, coarse to fine under the quasi-articulated prior
// with the parts the bends define, and prints what each level did (the manual's example).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: articulated_coarse_to_fine_example MESH   (e.g. data/matching/capsule.off)\n";
    return 1;
  }
  Mesh template_mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], template_mesh)) return 1;
  const double diagonal = SMF::Discrete_geometry::from_mesh(template_mesh).bounding_box_diagonal();
  SMM::resample(template_mesh, 0.02 * diagonal);  // finer, so that a coarser level is worth it

  // The target: both ends bent (at x = 1.5 by 50 degrees, at x = -1.5 by 40), remeshed.
  std::vector<SMM::Joint_bend> bends(2);
  bends[0].point = {1.5, 0, 0};  bends[0].normal = {1, 0, 0};  bends[0].degrees = 50;
  bends[1].point = {-1.5, 0, 0}; bends[1].normal = {-1, 0, 0}; bends[1].degrees = 40;
  SMM::Pose_pair_options pose;
  pose.band_width = 0.15;           // relative to the diagonal: room for a smooth bend
  pose.remesh_edge_length = 0.025;  // relative to the diagonal
  const SMM::Pose_pair<Mesh> pair = SMM::make_pose_pair(template_mesh, bends, pose);

  // One part per side of each bend (pair.labels: 0 the middle, 1 and 2 the ends).
  const SMF::Part_segmentation parts(SMF::Discrete_geometry::from_mesh(template_mesh), pair.labels);
  SMF::Quasi_articulated_prior prior(parts);
  SMM::Matching_options options;
  options.levels = 2;  // a level of a tenth of the vertices, then the inputs
  const SMM::Matching_result result = SMM::match_meshes(template_mesh, pair.target, prior, options);

  for (const SMM::Matching_level& level : result.levels)
    std::cout << "level: " << level.template_vertices << " template and " << level.target_vertices
              << " target vertices, " << level.iterations << " steps, " << level.seconds << " s\n";
  std::cout << SMF::to_string(result.status) << ", distance " << result.initial_distance << " -> "
            << result.final_distance << "\n";
  return result.ok() && result.levels.size() == 2 && result.final_distance < 0.5 * result.initial_distance ? 0 : 2;
}
