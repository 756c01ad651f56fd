// Matches CGAL's armadillo onto a copy bent at both elbows and a knee without being told its
// parts (the manual's example of match_meshes' default): the spectral start maps the template
// onto the target, the near-rigid parts of that map's motion become the articulated prior's
// parts, and the flow starts from the articulated pose those parts fit. Prints the parts found
// and how far the match ends from the ground truth.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_matching/fit_part_motions.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/motion_segmentation.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <cmath>
#include <iostream>
#include <set>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: label_free_matching_example armadillo.off   (CGAL's, from libcgal-demo)\n";
    return 1;
  }
  Mesh template_mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], template_mesh)) return 1;
  const double diagonal = SMF::Discrete_geometry::from_mesh(template_mesh).bounding_box_diagonal();
  SMM::resample(template_mesh, 0.02 * diagonal);  // about 2.3K vertices: a quick example

  // The target: the elbows bent by 45 and -45 degrees, the left knee by 40 (about the x axis),
  // remeshed; its labels are not used below, only its ground truth to measure the result.
  const Eigen::Vector3d down_z(0, 0, -1), down_y(0, -1, 0);
  const std::vector<SMM::Joint_bend> bends{{{-52, 65, -20}, down_z, 45, std::nullopt},
                                           {{52, 65, -15}, down_z, -45, std::nullopt},
                                           {{-32, -25, 11}, down_y, 40, Eigen::Vector3d::UnitX()}};
  SMM::Pose_pair_options pose;
  pose.remesh_edge_length = 0.021;  // relative to the diagonal: a sampling of its own
  const SMM::Pose_pair<Mesh> pair = SMM::make_pose_pair(template_mesh, bends, pose);

  // The spectral start, the parts of its motion, and the articulated pose they fit.
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(template_mesh);
  const SMF::Discrete_geometry target = SMF::Discrete_geometry::from_mesh(pair.target);
  SMM::Matching_options options;
  options.initialization = SMM::Matching_initialization::spectral;
  options.spectral_images = SMM::spectral_start_positions(rest, target, options);
  const std::vector<int> labels = SMM::motion_segmentation(rest, options.spectral_images);
  const SMF::Part_segmentation parts(rest, labels);
  options.spectral_images = SMM::fit_part_motions(rest, parts, options.spectral_images);

  SMF::Quasi_articulated_prior prior(parts);
  const SMM::Matching_result result = SMM::match_meshes(template_mesh, pair.target, prior, options);

  const SMF::Vertex_matrix matched = SMF::Discrete_geometry::from_mesh(template_mesh).positions();
  const SMF::Vertex_matrix truth = SMF::Discrete_geometry::from_mesh(pair.ground_truth).positions();
  const double rms = std::sqrt((matched - truth).rowwise().squaredNorm().mean()) / diagonal;
  const std::size_t found = std::set<int>(labels.begin(), labels.end()).size();
  std::cout << found << " parts found; " << SMF::to_string(result.status) << ", distance "
            << result.initial_distance << " -> " << result.final_distance << "; correspondence RMS "
            << 100 * rms << "% of the diagonal\n";
  return result.ok() && found >= 3 && rms < 0.01 ? 0 : 2;
}
