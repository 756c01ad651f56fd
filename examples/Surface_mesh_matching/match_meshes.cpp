// match_meshes: deforms a template mesh onto a target by the flow of a soft distance under a
// chosen prior; with no arguments, a built-in demo on a pose pair made from CGAL's hand.
#include <CGAL/Surface_mesh_matching/IO/vertex_files.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>

#include "Command_line.h"
#include "Json_report.h"
#include "Matching_choices.h"
#include "Mesh_io.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
namespace PMP = CGAL::Polygon_mesh_processing;
using namespace command_line;

namespace {

struct Job {
  Surface_mesh template_mesh, target;
  std::string template_name, target_name;
  matching_choices::Prior_choice prior;
  std::string distance = "hausdorff";
  SMM::Matching_options options;
  std::string frames_dir;
  bool quiet = false;
  bool self_intersection_tests = false;  ///< refuse flow steps that create self-intersections
  bool automatic_parts = false;  ///< the articulated prior's parts from the spectral start's motion
  std::string segmentation;      ///< how the parts were found, when not given or automatic
  std::string parts_path;        ///< where to write the part labels used (empty: nowhere)
};

// "template_vertex target_vertex" lines: the target vertex's position becomes the landmark.
std::vector<SMM::Landmark> read_landmarks(const std::string& path, const Surface_mesh& tmpl,
                                          const Surface_mesh& target) {
  std::vector<SMM::Landmark> landmarks;
  for (const auto& [t, v] : SMM::IO::read_vertex_pairs(path, num_vertices(tmpl), num_vertices(target))) {
    const auto& p = target.point(Surface_mesh::Vertex_index(std::uint32_t(v)));
    landmarks.push_back({t, Eigen::RowVector3d(p.x(), p.y(), p.z())});
  }
  return landmarks;
}

std::size_t self_intersecting_pairs(const Surface_mesh& mesh) {
  std::vector<std::pair<Surface_mesh::Face_index, Surface_mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  return pairs.size();
}

// Intersecting face pairs of the matched template that the template did not have.
std::size_t created_intersections(const SMF::Discrete_geometry& rest, const Surface_mesh& matched) {
  using Guard = SMF::internal::Self_intersection_guard;
  return Guard::created_pairs(SMF::Discrete_geometry::from_mesh(matched).positions(), rest.faces(),
                              Guard::intersecting_pairs(rest.positions(), rest.faces()))
      .size();
}

std::size_t components(Surface_mesh mesh) {
  auto fcc = mesh.add_property_map<Surface_mesh::Face_index, std::size_t>("f:cc", 0).first;
  return PMP::connected_components(mesh, fcc);
}

SMF::Discrete_geometry checked_geometry(const Surface_mesh& mesh, const std::string& name) {
  try {
    return SMF::Discrete_geometry::from_mesh(mesh);
  } catch (const SMF::Invalid_input& e) {
    throw Bad_input(name + ": " + e.what());
  }
}

// One part per connected component of each label, with a warning for each label split.
std::vector<int> connected_parts(const std::vector<int>& labels, const Surface_mesh& mesh, const std::string& path) {
  std::vector<SMF::Split_part> splits;
  std::vector<int> parts = SMF::split_disconnected_parts(checked_geometry(mesh, "the template"), labels, &splits);
  for (const SMF::Split_part& s : splits) {
    std::ostringstream text;
    text << "warning: " << path << ": label " << s.label << " covers " << s.sizes.size()
         << " separate regions (";
    for (std::size_t k = 0; k < s.sizes.size(); ++k) text << (k ? ", " : "") << s.sizes[k];
    text << " vertices); each becomes its own part: the largest keeps label " << s.label << ", the others get";
    for (int l : s.new_labels) text << " " << l;
    std::cerr << text.str() << "\n";
  }
  return parts;
}

// Refuses far-apart or wildly scaled inputs unless asked to prealign them.
void check_placement(const SMF::Discrete_geometry& a, const SMF::Discrete_geometry& b, bool prealign) {
  if (prealign) return;
  const double scale_ratio = std::sqrt(a.area() / b.area());
  const double offset = (a.centroid() - b.centroid()).norm() / b.bounding_box_diagonal();
  if (scale_ratio > 3 || scale_ratio < 1.0 / 3 || offset > 1)
    throw Bad_input("the template and the target are far apart or differently scaled (size ratio " +
                    std::to_string(scale_ratio) + ", centroid offset " + std::to_string(offset) +
                    " diagonals): the flow starts from their placement; pass --prealign to align "
                    "centroids and areas first");
}

// The report's fields in the order they are set; counts stay integers, strings are escaped.
struct Report {
  Json json = Json::object();
  template <class Value>
  void field(const std::string& key, const Value& value) { json[key] = value; }
};

template <class Prior>
SMM::Matching_result run_with(Prior& prior, Job& job, Progress_bar& bar) {
  int frame = 0, steps = 0;
  const int budget = job.options.initialization == SMM::Matching_initialization::spectral
                         ? job.options.spectral_iterations_per_stage
                         : job.options.iterations_per_stage;
  const int expected = int(job.options.stages.size()) * budget + job.options.implicit_iterations;
  Surface_mesh frame_mesh = job.template_mesh;
  auto visitor = [&](const SMF::Flow_step& s) {
    ++steps;
    std::ostringstream text;
    text << "distance " << std::setprecision(5) << s.energy;
    bar.update(std::min(1.0, double(steps) / expected), text.str());
    if (!job.frames_dir.empty() && s.positions->rows() == Eigen::Index(num_vertices(frame_mesh))) {  // finest level
      SMF::write_positions(*s.positions, frame_mesh);
      std::ostringstream name;
      name << job.frames_dir << "/frame_" << std::setw(5) << std::setfill('0') << frame++ << ".off";
      write_mesh(name.str(), frame_mesh);
    }
    return true;
  };
  return SMM::match_meshes(job.template_mesh, job.target, prior, job.options,
                           CGAL::parameters::visitor(visitor).do_self_intersection_tests(job.self_intersection_tests));
}

// Matches, writes the outputs, returns the report.
Json run(Job& job, const std::string& output, const std::string& correspondence_path,
         const std::vector<std::pair<std::string, double>>& extra_fields = {}) {
  job.options.distance = matching_choices::distance_named(job.distance);

  const SMF::Discrete_geometry rest = checked_geometry(job.template_mesh, job.template_name);
  const SMF::Discrete_geometry target = checked_geometry(job.target, job.target_name);
  check_placement(rest, target, job.options.prealign);
  for (const auto& [mesh, name] : {std::pair<const Surface_mesh*, std::string>{&job.template_mesh, job.template_name},
                                   {&job.target, job.target_name}}) {
    if (const std::size_t n = components(*mesh); n > 1)
      std::cerr << "warning: " << name << " has " << n << " connected components\n";
    if (const std::size_t n = self_intersecting_pairs(*mesh))
      std::cerr << "warning: " << name << " already self-intersects (" << n << " face pairs)\n";
  }
  if (!job.frames_dir.empty()) std::filesystem::create_directories(job.frames_dir);
  Stopwatch clock;  // the automatic parts' spectral start and segmentation count too
  std::string segmentation = !job.segmentation.empty() ? job.segmentation : job.prior.labels.empty() ? "none" : "given";
  if (job.automatic_parts) {
    SMF::Discrete_geometry placed = rest;  // the fits see the template where the match starts
    if (job.options.prealign)
      placed.set_positions((std::sqrt(target.area() / rest.area()) * (rest.positions().rowwise() - rest.centroid())).rowwise() +
                           target.centroid());
    try {
      job.prior.labels = matching_choices::motion_labels(placed, target, job.options);
      segmentation = "automatic";
    } catch (const SMF::Invalid_input& e) {  // a mesh the spectral start cannot take
      std::cerr << "warning: no spectral start (" << e.what()
                << "), so no automatic parts: matched with the quasi-isometric prior from the plain start\n";
      job.prior.name = "isometric";
      job.options.initialization = SMM::Matching_initialization::plain;
    }
  }

  Progress_bar bar("matching", job.quiet);
  SMM::Matching_result result;
  try {
    result = matching_choices::with_prior(job.prior, rest, [&](auto& prior) { return run_with(prior, job, bar); });
  } catch (const SMF::Invalid_input& e) {
    throw Bad_input(e.what());  // library messages name their component
  }
  const double seconds = clock.seconds();
  bar.finish();
  if (result.failed())
    throw Failure("match_meshes: the flow failed (" + std::string(SMF::to_string(result.status)) + ")");
  if (!result.spectral_start_failure.empty())
    std::cerr << "warning: no spectral start (" << result.spectral_start_failure << "); the match started plain\n";
  if (!result.ok())
    std::cerr << "warning: the flow stalled (no shorter step decreased the distance); OUT is its last state\n";

  write_mesh(output, job.template_mesh);
  if (!job.parts_path.empty()) {  // one label per line, as --segmentation reads them
    std::ofstream out(job.parts_path);
    if (!out) throw Failure("cannot write " + job.parts_path);
    for (int label : job.prior.labels) out << label << "\n";
  }
  if (!correspondence_path.empty()) {
    std::ofstream out(correspondence_path);
    if (!out) throw Failure("cannot write " + correspondence_path);
    out << "# template_vertex target_face b0 b1 b2 x y z\n" << std::setprecision(12);
    for (std::size_t i = 0; i < result.correspondence.size(); ++i) {
      const auto& c = result.correspondence[i];
      out << i << " " << c.face << " " << c.barycentric[0] << " " << c.barycentric[1] << " "
          << c.barycentric[2] << " " << c.point(0) << " " << c.point(1) << " " << c.point(2) << "\n";
    }
  }

  const double diagonal = target.bounding_box_diagonal();
  const SMF::Discrete_geometry deformed = SMF::Discrete_geometry::from_mesh(job.template_mesh);
  // The last stage's pseudo-Hausdorff distance with the matcher's neighbourhoods: all pairs only
  // while P Q is small, as in the flow (an all-pairs evaluation here cost O(PQ) on any size).
  SMM::Distance_options last = SMM::internal::distance_options(job.options, rest.number_of_vertices(),
                                                               target.number_of_vertices(), job.options.stages.back());
  last.curvature_weight = 0;  // the plain distance, whatever the flow's
  const SMM::Pseudo_hausdorff_energy pseudo(target, rest, last);
  Report report;
  report.field("template", job.template_name);
  report.field("target", job.target_name);
  report.field("template_vertices", rest.number_of_vertices());
  report.field("target_vertices", target.number_of_vertices());
  report.field("prior", job.prior.name);
  report.field("segmentation", segmentation);
  if (!job.prior.labels.empty())
    report.field("parts", std::set<int>(job.prior.labels.begin(), job.prior.labels.end()).size());
  report.field("distance", job.distance);
  report.field("neighbourhood_limit", job.options.neighbourhood_limit);
  report.field("curvature_weight", job.options.curvature_weight);
  report.field("curvature_smoothing", job.options.curvature_smoothing);
  report.field("precomputed_grid", job.options.precomputed_grid);
  if (job.options.precomputed_grid) report.field("grid_spacing", job.options.grid_spacing);
  report.field("status", SMF::to_string(result.status));
  report.field("iterations", result.iterations);
  Json levels = Json::array();
  for (const SMM::Matching_level& l : result.levels)
    levels.push_back({{"template_vertices", l.template_vertices}, {"target_vertices", l.target_vertices},
                      {"iterations", l.iterations}, {"seconds", l.seconds}});
  report.field("levels", levels);
  report.field("init", matching_choices::initialization_name(job.options.initialization));
  report.field("initialization_used", matching_choices::initialization_name(result.initialization_used));
  report.field("spectral_seconds", result.spectral_seconds);
  if (!result.spectral_start_failure.empty()) report.field("spectral_start_failure", result.spectral_start_failure);
  if (std::isfinite(result.spectral_start_distance)) report.field("coarse_distance_from_spectral_start", result.spectral_start_distance);
  if (std::isfinite(result.plain_start_distance)) report.field("coarse_distance_from_plain_start", result.plain_start_distance);
  report.field("seconds", seconds);
  report.field("preparation_seconds", result.preparation_seconds);
  report.field("correspondence_seconds", result.correspondence_seconds);
  report.field("pseudo_hausdorff_initial", pseudo.value(rest));
  report.field("pseudo_hausdorff_final", pseudo.value(deformed));
  report.field("hausdorff_final", PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                                      job.template_mesh, job.target, 1e-4 * diagonal));
  report.field("bbox_diagonal", diagonal);
  report.field("self_intersections", self_intersecting_pairs(job.template_mesh));
  report.field("self_intersection_tests", job.self_intersection_tests ? "on" : "off");
  report.field("self_intersections_created", created_intersections(rest, job.template_mesh));
  for (const auto& [key, value] : extra_fields) report.field(key, value);
  return report.json;
}

int run_demo(bool quiet, bool self_intersection_tests) {
  const std::string path = std::string(CGAL_SAMPLE_MESH_DIR) + "/hand.off";
  Job job;
  job.template_mesh = read_mesh(path);
  job.template_name = path;
  job.target_name = "pose pair of hand.off";
  job.self_intersection_tests = self_intersection_tests;
  std::vector<SMM::Joint_bend> bends(3);
  bends[0].point = {0.2, -0.21, 0.25}; bends[0].normal = {0, -1, 0}; bends[0].degrees = 30;
  bends[1].point = {0.2, -0.32, 0.2};  bends[1].normal = {0, -1, 0}; bends[1].degrees = 45;
  bends[2].point = {0, 0, -0.35};      bends[2].normal = {0, 0, 1};  bends[2].degrees = 30;
  SMM::Pose_pair_options pose;
  pose.remesh_edge_length = 0.03;
  std::cout << "Demo: CGAL's hand.off (" << num_vertices(job.template_mesh)
            << " vertices) bent at two thumb joints and the wrist (30, 45, 30 degrees),\n"
               "remeshed; matched back with the quasi-articulated prior and the bends' part labels.\n\n";
  SMM::Pose_pair<Surface_mesh> pair = SMM::make_pose_pair(job.template_mesh, bends, pose);
  job.target = pair.target;
  job.prior.labels = pair.labels;
  job.prior.name = "articulated";
  job.options.iterations_per_stage = 100;  // as close to the ground truth as 300, in a third of the time
  // the thumb's 75-degree bend needs the pull of all pairs: 77% of the vertices within 2% of
  // the diagonal, against 49% with nearest neighbourhoods
  job.options.all_pairs_limit = 4e6;
  job.quiet = quiet;
  // correspondence error against the ground truth, filled in after the match
  const std::string tmp = (std::filesystem::temp_directory_path() / "match_meshes_demo.off").string();
  Surface_mesh truth = pair.ground_truth;
  Json report = run(job, tmp, "");
  const SMF::Vertex_matrix result = SMF::Discrete_geometry::from_mesh(job.template_mesh).positions();
  const SMF::Vertex_matrix expected = SMF::Discrete_geometry::from_mesh(truth).positions();
  const double diagonal = SMF::Discrete_geometry::from_mesh(job.target).bounding_box_diagonal();
  const double rms = std::sqrt((result - expected).rowwise().squaredNorm().mean());
  std::size_t within = 0;
  for (Eigen::Index i = 0; i < result.rows(); ++i) within += (result.row(i) - expected.row(i)).norm() <= 0.02 * diagonal;
  std::filesystem::remove(tmp);
  report["correspondence_rms_percent_of_diagonal"] = 100 * rms / diagonal;
  report["share_within_2_percent"] = double(within) / result.rows();
  std::cout << json_text(report);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  return run_tool("match_meshes", [&] {
    Arguments args(
        "match_meshes", "TEMPLATE TARGET -o OUT [options]   (no arguments: run the built-in demo)",
        "Deforms TEMPLATE onto TARGET (any sampling) by the gradient flow of a soft distance\n"
        "under a prior; OUT has TEMPLATE's connectivity.",
        {{"prior", "NAME", std::string(matching_choices::prior_names()) + " (default articulated)"},
         {"segmentation", "LABELS", "one integer part label per template vertex for the articulated prior (a label on\n"
                                    "                              separate regions gives one part each); or auto (the default): the\n"
                                    "                              near-rigid parts of the spectral start's motion (one rigid motion per\n"
                                    "                              part, boundaries by graph cut), and the match starts from the pose\n"
                                    "                              those parts' motions fit; meshes the spectral start cannot take are\n"
                                    "                              matched with the isometric prior from the plain start, with a warning;\n"
                                    "                              or sdf[:K]: parts by thickness (CGAL's shape diameter function and\n"
                                    "                              graph cut, K clusters, default 5), from the template alone"},
         {"part-tree", "FILE", "'child parent' label lines (default: inferred, root = largest part)"},
         {"tet-quality", "Q", "volumetric: TetGen's radius-edge ratio bound, >= 1 (default 2)"},
         {"tet-max-volume", "F", "volumetric: TetGen's tetrahedron volume bound, a fraction of the enclosed volume (default 0: none)"},
         {"distance", "NAME", "hausdorff (default), hausdorff-one-sided (partial template: the soft maximum of\n"
                              "                              its distance to the target), l2, l2-one-sided (partial template),\n"
                              "                              l2-partial-target"},
         {"curvature-weight", "W", "gamma >= 0 of the curvature-enhanced distance: pairs of different Gaussian\n"
                                   "                              curvature count as farther apart by the factor 1 + W (dK)^2, dK\n"
                                   "                              the difference of the curvatures times the squared target diagonal\n"
                                   "                              (default 0: off)"},
         {"curvature-smoothing", "B", "beta in [0, 1] of that distance's curvatures, smoothed once as\n"
                                      "                              ((1 - B) Id + B h^2 Laplacian) K_G (default 0: none)"},
         {"precomputed-grid", "", "with hausdorff-one-sided or l2-one-sided: the flow reads the template's soft\n"
                                  "                              distances and their gradients off a grid precomputed around each\n"
                                  "                              level's target and stage (trilinear interpolation): steps far\n"
                                  "                              cheaper than all pairs, 2-6x than nearest neighbourhoods, after a\n"
                                  "                              build of seconds; the pull is blurred within about a grid cell of\n"
                                  "                              the target (the report's distances are exact)"},
         {"grid-spacing", "S", "spacing of that grid in mean edge lengths of the target (default 0.5)"},
         {"landmarks", "FILE", "'template_vertex target_vertex' lines"},
         {"landmark-weight", "W", "weight of the landmark term (default 1)"},
         {"iterations", "N", "explicit steps per continuation stage on the coarsest level (default 100 with the spectral start, 300 with --init plain)"},
         {"levels", "N", "coarse-to-fine levels, the input included (default 0: by size; 1: input only)"},
         {"neighbourhood-limit", "N", "at most N points in each nearest neighbourhood of the distance, its nearest\n"
                                      "                              ones (default 16; 0: no limit, slower on far limbs of fine meshes)"},
         {"prealign", "", "align centroids and areas before matching"},
         {"init", "NAME", "spectral (default) or plain: spectral puts the template on a functional-map\n"
                          "                              correspondence (simplified copies of both meshes), flows it there under the\n"
                          "                              prior on the coarsest level, then matches (also from plain there, keeping\n"
                          "                              the lower distance; the report says which; meshes too small or of several\n"
                          "                              components start plain with a warning)"},
         {"report", "FILE", "write the JSON report there too"},
         {"write-parts", "FILE", "write the articulated prior's part labels (one per template vertex, as --segmentation reads them)"},
         {"correspondence", "FILE", "per template vertex: target face, barycentric coordinates, point"},
         {"frames", "DIR", "write the template after every accepted step as DIR/frame_NNNNN.off"},
         {"self-intersection-tests", "", "refuse flow steps that create self-intersecting face pairs the template\n"
                                         "did not have (exact predicates; faces about to meet slide along each other,\n"
                                         "else the step is shortened; the report counts pairs created either way)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return int(exit_ok);
    }
    if (args.positional().empty() && !args.has("o")) return run_demo(args.has("quiet"), args.has("self-intersection-tests"));
    if (args.positional().size() != 2) throw Bad_input("match_meshes: expected TEMPLATE and TARGET (see --help)");
    if (!args.has("o")) throw Bad_input("match_meshes: missing -o OUT");
    Job job;
    job.template_name = args.positional()[0];
    job.target_name = args.positional()[1];
    job.template_mesh = read_mesh(job.template_name);
    job.target = read_mesh(job.target_name);
    // The default measured best: the articulated prior on the parts of the spectral start's
    // motion (0.43-0.68% RMS on the armadillo, man and camel pose pairs, against 1.2-1.4% with
    // the quasi-isometric prior from the same start).
    job.prior.name = args.get("prior", "articulated");
    job.distance = args.get("distance", job.distance);
    job.quiet = args.has("quiet");
    job.self_intersection_tests = args.has("self-intersection-tests");
    job.frames_dir = args.get("frames");
    job.parts_path = args.get("write-parts");
    job.options.prealign = args.has("prealign");
    job.options.initialization = matching_choices::initialization_named(args.get("init", "spectral"));
    const long levels = args.get_int("levels", 0);
    if (levels < 0) throw Bad_input("match_meshes: --levels must be >= 0 (0 chooses by size)");
    job.options.levels = int(levels);
    job.options.landmark_weight = args.get_double("landmark-weight", job.options.landmark_weight);
    job.options.curvature_weight = args.get_double("curvature-weight", job.options.curvature_weight);  // finite
    if (job.options.curvature_weight < 0)
      throw Bad_input("match_meshes: --curvature-weight must be >= 0 (0: off)");
    job.options.curvature_smoothing = args.get_double("curvature-smoothing", job.options.curvature_smoothing);
    if (!(job.options.curvature_smoothing >= 0 && job.options.curvature_smoothing <= 1))
      throw Bad_input("match_meshes: --curvature-smoothing must be in [0, 1]");
    job.options.precomputed_grid = args.has("precomputed-grid");
    job.options.grid_spacing = args.get_double("grid-spacing", job.options.grid_spacing);
    if (!(job.options.grid_spacing > 0)) throw Bad_input("match_meshes: --grid-spacing must be positive");
    if (job.options.precomputed_grid && job.distance != "hausdorff-one-sided" && job.distance != "l2-one-sided")
      throw Bad_input("match_meshes: --precomputed-grid needs --distance hausdorff-one-sided or l2-one-sided");
    const long limit = args.get_int("neighbourhood-limit", job.options.neighbourhood_limit);
    if (limit < 0 || limit > 1000000) throw Bad_input("match_meshes: --neighbourhood-limit must be in [0, 1000000] (0: no limit)");
    job.options.neighbourhood_limit = int(limit);
    if (args.has("iterations")) {
      const long iterations = args.get_int("iterations", job.options.iterations_per_stage);
      if (iterations < 1) throw Bad_input("match_meshes: --iterations must be positive");
      job.options.iterations_per_stage = job.options.spectral_iterations_per_stage = int(iterations);
    }
    job.prior.volumetric.tetrahedron_quality =
        args.get_double("tet-quality", job.prior.volumetric.tetrahedron_quality);
    job.prior.volumetric.max_tetrahedron_volume =
        args.get_double("tet-max-volume", job.prior.volumetric.max_tetrahedron_volume);
    // the readers' File_error (an invalid_argument) names the file and line: exit code 1
    const std::string segmentation = args.get("segmentation", "auto");
    if (job.prior.name == "articulated" && segmentation == "auto") {
      if (args.has("part-tree")) throw Bad_input("match_meshes: --part-tree names the labels of a given --segmentation");
      if (job.options.initialization != SMM::Matching_initialization::spectral)
        throw Bad_input("match_meshes: automatic parts (--segmentation auto) come from the spectral start (--init spectral)");
      job.automatic_parts = true;
    } else if (segmentation == "sdf" || segmentation.rfind("sdf:", 0) == 0) {
      SMF::Sdf_part_labels_options sdf;
      if (segmentation.size() > 4) {
        try {
          sdf.clusters = std::stoi(segmentation.substr(4));
        } catch (const std::exception&) {
          throw Bad_input("match_meshes: --segmentation sdf:K needs an integer K, not '" + segmentation.substr(4) + "'");
        }
      }
      try {
        job.prior.labels = SMF::sdf_part_labels(checked_geometry(job.template_mesh, job.template_name), sdf);
      } catch (const SMF::Invalid_input& e) {
        throw Bad_input(std::string("match_meshes: ") + e.what());
      }
      job.segmentation = "sdf";
    } else if (args.has("segmentation") && segmentation != "auto") {
      job.prior.labels = SMM::IO::read_vertex_labels(segmentation, num_vertices(job.template_mesh));
    }
    if (args.has("part-tree")) job.prior.part_tree = SMM::IO::read_part_tree(args.get("part-tree"));
    else if (!job.prior.labels.empty())  // a given tree names labels: there a split label stays refused
      job.prior.labels = connected_parts(job.prior.labels, job.template_mesh, args.get("segmentation"));
    if (args.has("landmarks"))
      job.options.landmarks = read_landmarks(args.get("landmarks"), job.template_mesh, job.target);
    const Json report = run(job, args.get("o"), args.get("correspondence"));
    if (args.has("report")) write_json(args.get("report"), report);
    std::cout << json_text(report);
    return int(exit_ok);
  });
}
