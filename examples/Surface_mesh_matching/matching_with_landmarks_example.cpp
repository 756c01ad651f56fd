// Matches a mesh onto a bent, remeshed copy of itself with a few landmarks, and prints how far
// the landmark vertices are from their true positions before and after (the manual's example).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_flows/Quasi_isometric_prior.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: matching_with_landmarks_example MESH   (e.g. data/matching/capsule.off)\n";
    return 1;
  }
  Mesh template_mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], template_mesh)) return 1;

  // The target: the part beyond x = 1.5 bent by 60 degrees, then remeshed and reordered, so that
  // no target vertex is a template vertex; the ground truth is where each template vertex went.
  SMM::Joint_bend bend;
  bend.point = {1.5, 0, 0};
  bend.normal = {1, 0, 0};
  bend.degrees = 60;
  SMM::Pose_pair_options pose;
  pose.band_width = 0.15;          // relative to the diagonal: room for a smooth 60-degree bend
  pose.remesh_edge_length = 0.05;  // relative to the diagonal
  const SMM::Pose_pair<Mesh> pair = SMM::make_pose_pair(template_mesh, {bend}, pose);
  const SMF::Vertex_matrix truth = SMF::Discrete_geometry::from_mesh(pair.ground_truth).positions();

  // Landmarks: template vertices and the target points they should reach (here their true
  // positions): two on the bent tip, one on the other tip, one in the middle of a flank.
  SMM::Matching_options options;
  for (int v : {8, 9, 10, 16}) options.landmarks.push_back({v, truth.row(v)});
  // On a mesh this coarse the distance lets the bent tip slide along the target: weight 1 leaves
  // the landmarks at a third of their initial distance from their targets, weight 10 at a tenth.
  options.landmark_weight = 10;
  auto landmark_error = [&](const Mesh& mesh) {  // mean distance of the landmarks from their targets
    const SMF::Vertex_matrix X = SMF::Discrete_geometry::from_mesh(mesh).positions();
    double sum = 0;
    for (const SMM::Landmark& l : options.landmarks) sum += (X.row(l.vertex) - l.target).norm();
    return sum / double(options.landmarks.size());
  };

  const double before = landmark_error(template_mesh);
  SMF::Quasi_isometric_prior prior;
  const SMM::Matching_result result = SMM::match_meshes(template_mesh, pair.target, prior, options);
  // template_mesh now lies on the target; result.correspondence[i] = {target face, barycentric, point}
  const double after = landmark_error(template_mesh);
  std::cout << SMF::to_string(result.status) << " after " << result.iterations << " steps\n"
            << "landmark error " << before << " -> " << after << "\n"
            << "distance " << result.initial_distance << " -> " << result.final_distance << "\n";
  return result.ok() && after < 0.2 * before ? 0 : 2;
}
