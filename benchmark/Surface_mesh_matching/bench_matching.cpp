// SPDX-License-Identifier: LGPL-3.0-or-later
// Matching benchmark (doc/Surface_mesh_matching/benchmark.md). Cases: pose pairs with known
// correspondence made from CGAL's meshes (joint bends, the target remeshed, one cropped) and the
// bear pair of the shared data (two meshings of two poses, with and without its 6 landmarks).
// For each case, prior and distance: match_meshes' correspondence error against the ground
// truth, exact symmetric Hausdorff distance, landmark error, iterations and seconds; the same
// cases by the peer (non-rigid ICP with an ARAP term) in the same run; and a scaling run
// (seconds per flow iteration against P + Q). Writes JSON.

#include "Arap_icp_peer.h"
#include "Command_line.h"
#include "Json_report.h"
#include "Matching_choices.h"
#include "Mesh_io.h"

#include <CGAL/Surface_mesh_flows/internal/Self_intersection_guard.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <set>
#include <sys/resource.h>
#include <sstream>

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM = CGAL::Surface_mesh_matching;
using command_line::Surface_mesh;

struct Case {
  std::string name;
  Surface_mesh template_mesh, target;
  std::optional<SMF::Vertex_matrix> ground_truth;  // template vertex i belongs at row i
  std::vector<int> labels;                         // parts the bends imply (pose pairs only)
  std::vector<std::pair<int, int>> landmarks;      // (template vertex, target vertex)
  bool use_landmarks = false;
  std::vector<std::string> distances;
};

// A pose pair of one of CGAL's sample meshes: 2-3 bends of 30-60 degrees on limbs, the target
// remeshed (edge length relative to the diagonal) so that its vertices are not the template's;
// the template itself resampled first when `template_edge` > 0.
Case pose_case(const std::string& name, const std::string& file, const std::vector<SMM::Joint_bend>& bends,
               double remesh, std::vector<std::string> distances,
               const SMM::Crop_region& crop = SMM::Crop_region(), double template_edge = 0) {
  Case c;
  c.name = name;
  c.template_mesh = command_line::read_mesh(std::string(CGAL_SAMPLE_MESH_DIR) + "/" + file);
  if (template_edge > 0)
    SMM::resample(c.template_mesh,
                  template_edge * SMF::Discrete_geometry::from_mesh(c.template_mesh).bounding_box_diagonal());
  SMM::Pose_pair_options options;
  options.remesh_edge_length = remesh;
  options.crop = crop;
  SMM::Pose_pair<Surface_mesh> pair = SMM::make_pose_pair(c.template_mesh, bends, options);
  c.target = std::move(pair.target);
  c.ground_truth = SMF::Discrete_geometry::from_mesh(pair.ground_truth).positions();
  c.labels = std::move(pair.labels);
  c.distances = std::move(distances);
  return c;
}

std::vector<Case> pose_cases(const std::set<std::string>& wanted) {
  using V = Eigen::Vector3d;
  const V down_z(0, 0, -1), down_y(0, -1, 0), x(1, 0, 0);
  const std::vector<std::string> both{"hausdorff", "l2"};
  std::vector<Case> cases;
  auto want = [&](const std::string& n) { return wanted.empty() || wanted.count(n) > 0; };
  if (want("hand"))  // two thumb joints and the wrist (the demo's pair)
    cases.push_back(pose_case("hand", "hand.off",
                              {SMM::Joint_bend{V(0.2, -0.21, 0.25), down_y, 30}, SMM::Joint_bend{V(0.2, -0.32, 0.2), down_y, 45},
                               SMM::Joint_bend{V(0, 0, -0.35), V(0, 0, 1), 30}},
                              0.03, both));
  if (want("hand-cropped"))  // the same pair, the target's forearm stub cut off (a partial scan)
    cases.push_back(pose_case("hand-cropped", "hand.off",
                              {SMM::Joint_bend{V(0.2, -0.21, 0.25), down_y, 30}, SMM::Joint_bend{V(0.2, -0.32, 0.2), down_y, 45},
                               SMM::Joint_bend{V(0, 0, -0.35), V(0, 0, 1), 30}},
                              0.03, {"l2-partial-target", "hausdorff"},
                              SMM::Crop_region::half_space(V(0, 0, -0.38), down_z)));
  if (want("armadillo"))  // both elbows and a knee
    cases.push_back(pose_case("armadillo", "armadillo.off",
                              {SMM::Joint_bend{V(-52, 65, -20), down_z, 45}, SMM::Joint_bend{V(52, 65, -15), down_z, -45},
                               SMM::Joint_bend{V(-32, -25, 11), down_y, 40, x}},
                              0.008, both));
  // The same joints bent twice as far, a start far from the answer; only when asked for by name.
  if (wanted.count("armadillo-strong"))
    cases.push_back(pose_case("armadillo-strong", "armadillo.off",
                              {SMM::Joint_bend{V(-52, 65, -20), down_z, 90}, SMM::Joint_bend{V(52, 65, -15), down_z, -90},
                               SMM::Joint_bend{V(-32, -25, 11), down_y, 80, x}},
                              0.008, both));
  const std::vector<SMM::Joint_bend> man_bends{SMM::Joint_bend{V(-0.185, 0.04, 0.1), down_z, 50, x},
                                               SMM::Joint_bend{V(0.128, -0.09, 0.1), down_z, -40, x},
                                               SMM::Joint_bend{V(-0.123, 0.076, -0.25), down_z, 35, x}};
  if (want("man"))  // both elbows and a knee
    cases.push_back(pose_case("man", "man.off", man_bends, 0.008, both));
  // The full-body class of the text's multiresolution figure (about 28K vertices on both sides,
  // sampled differently); only when asked for by name.
  if (wanted.count("man-28k"))
    cases.push_back(pose_case("man-28k", "man.off", man_bends, 0.0049, both, SMM::Crop_region(), 0.0048));
  if (wanted.count("man-strong"))  // the same joints bent about twice as far (both modes get trapped)
    cases.push_back(pose_case("man-strong", "man.off",
                              {SMM::Joint_bend{V(-0.185, 0.04, 0.1), down_z, 90, x},
                               SMM::Joint_bend{V(0.128, -0.09, 0.1), down_z, -80, x},
                               SMM::Joint_bend{V(-0.123, 0.076, -0.25), down_z, 70, x}},
                              0.008, both));
  if (want("camel"))  // a front and a hind knee, and the neck
    cases.push_back(pose_case("camel", "camel.off",
                              {SMM::Joint_bend{V(0.035, -0.3, 0.02), down_y, 40, x}, SMM::Joint_bend{V(-0.041, -0.3, -0.45), down_y, -35, x},
                               SMM::Joint_bend{V(0, 0.42, 0.33), V(0, 0, 1), 30, x}},
                              0.01, both));
  return cases;
}

// The bear pair (shared data): no ground truth; scored by Hausdorff and landmark error.
std::vector<Case> bear_cases(const std::set<std::string>& wanted) {
  const std::string dir = std::string(SHARED_DATA_DIR) + "/meshes/bear_pair";
  std::vector<Case> cases;
  if (!std::filesystem::exists(dir + "/bear.off")) {
    std::cerr << "bear pair: " << dir << " not found, skipped\n";
    return cases;
  }
  for (bool landmarks : {false, true}) {
    Case c;
    c.name = landmarks ? "bear+landmarks" : "bear";
    if (!wanted.empty() && !wanted.count(c.name)) continue;
    c.template_mesh = command_line::read_mesh(dir + "/bear.off");
    c.target = command_line::read_mesh(dir + "/bear_bis.off");
    std::ifstream in(dir + "/bear_bear_bis.corr");
    for (int a, b; in >> a >> b;) c.landmarks.emplace_back(a, b);
    c.use_landmarks = landmarks;
    c.distances = {"hausdorff"};
    cases.push_back(std::move(c));
  }
  return cases;
}

Eigen::RowVector3d row(const Surface_mesh::Point& p) { return {p.x(), p.y(), p.z()}; }

struct Scores {
  double correspondence_rms = -1, correspondence_within_2_percent = -1, correspondence_max = -1;
  double hausdorff = 0, landmark_error = -1;  // all relative to the target's diagonal
};

Scores score(const Case& c, const Surface_mesh& deformed, double diagonal) {
  Scores s;
  s.hausdorff = PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
                    deformed, c.target, 1e-4 * diagonal) / diagonal;
  SMF::Vertex_matrix X(Eigen::Index(num_vertices(deformed)), 3);  // a vertex map can have collapsed faces
  for (Surface_mesh::Vertex_index v : vertices(deformed)) X.row(Eigen::Index(v.idx())) = row(deformed.point(v));
  if (c.ground_truth) {
    const Eigen::VectorXd error = (X - *c.ground_truth).rowwise().norm() / diagonal;
    s.correspondence_rms = std::sqrt(error.squaredNorm() / double(error.size()));
    s.correspondence_within_2_percent = (error.array() <= 0.02).cast<double>().mean();
    s.correspondence_max = error.maxCoeff();
  }
  if (!c.landmarks.empty()) {
    double sum = 0;
    for (const auto& [a, b] : c.landmarks)
      sum += (X.row(a) - row(c.target.point(Surface_mesh::Vertex_index(std::uint32_t(b))))).norm();
    s.landmark_error = sum / double(c.landmarks.size()) / diagonal;
  }
  return s;
}

// The results: named arrays of records, each record's fields in the order they are set.
class Json_writer {
public:
  void begin_array(const std::string& name) {
    array_ = name;
    document_[name] = command_line::Json::array();
  }
  void begin_record() { record_ = command_line::Json::object(); }
  template <class Value>
  void field(const std::string& key, const Value& value) { record_[key] = value; }
  void end_record() { document_[array_].push_back(record_); }
  const command_line::Json& document() const { return document_; }

private:
  command_line::Json document_ = command_line::Json::object(), record_;
  std::string array_;
};

void write_scores(Json_writer& json, const Scores& s) {
  json.field("hausdorff_percent", 100 * s.hausdorff);
  if (s.correspondence_rms >= 0) {
    json.field("correspondence_rms_percent", 100 * s.correspondence_rms);
    json.field("share_within_2_percent", s.correspondence_within_2_percent);
    json.field("correspondence_max_percent", 100 * s.correspondence_max);
  }
  if (s.landmark_error >= 0) json.field("landmark_error_percent", 100 * s.landmark_error);
}

struct Settings {
  std::vector<std::string> priors{"l2", "rigid", "articulated", "isometric", "rigid-h1"};
  std::set<std::string> distances;  // empty: each case's own list
  std::vector<int> levels{0};        // Matching_options::levels: 0 by size, 1 single level
  std::vector<int> budgets{0};       // Matching_options::iterations_per_stage; 0 its default
  std::vector<int> refinements{-1};  // Matching_options::refinement_iterations; -1 its default
  std::vector<int> limits{-1};       // Matching_options::neighbourhood_limit; -1 its default
  std::vector<std::string> inits{"plain"};  // Matching_options::initialization
  std::vector<int> guards{0};                // do_self_intersection_tests: 0 off, 1 on
  bool peer = true;
  SMM::Motion_segmentation_options motion;  // articulated-auto
  bool fit_pose = true;
};

void run_case(const Case& c, const Settings& settings, Json_writer& json) {
  const SMF::Discrete_geometry rest = SMF::Discrete_geometry::from_mesh(c.template_mesh);
  const double diagonal = SMF::Discrete_geometry::from_mesh(c.target).bounding_box_diagonal();
  using Guard = SMF::internal::Self_intersection_guard;
  const std::vector<Guard::Face_pair> template_pairs = Guard::intersecting_pairs(rest.positions(), rest.faces());
  auto created_intersections = [&](const Surface_mesh& mesh) {  // pairs the template did not have
    return Guard::created_pairs(SMF::Discrete_geometry::from_mesh(mesh).positions(), rest.faces(), template_pairs).size();
  };
  auto begin = [&](const std::string& method, const std::string& prior, const std::string& distance) {
    json.begin_record();
    json.field("case", c.name);
    json.field("method", method);
    json.field("prior", prior);
    json.field("distance", distance);
    json.field("template_vertices", num_vertices(c.template_mesh));
    json.field("target_vertices", num_vertices(c.target));
  };
  begin("initial", "", "");
  write_scores(json, score(c, c.template_mesh, diagonal));
  json.end_record();
  if (c.ground_truth) {  // the remeshing alone: Hausdorff distance of the true pose to the target
    Surface_mesh truth = c.template_mesh;
    SMF::write_positions(*c.ground_truth, truth);
    begin("ground truth", "", "");
    write_scores(json, score(c, truth, diagonal));
    json.field("self_intersections_created", created_intersections(truth));
    json.end_record();
  }

  if (std::count(settings.inits.begin(), settings.inits.end(), "spectral")) {  // the start's vertex map alone
    SMM::Matching_options options;
    if (c.use_landmarks)
      for (const auto& [a, b] : c.landmarks)
        options.landmarks.push_back({a, row(c.target.point(Surface_mesh::Vertex_index(std::uint32_t(b))))});
    command_line::Stopwatch clock;
    Surface_mesh start = c.template_mesh;
    SMF::write_positions(SMM::spectral_start_positions(rest, SMF::Discrete_geometry::from_mesh(c.target), options), start);
    const double seconds = clock.seconds();
    begin("spectral start", "", "");
    json.field("seconds", seconds);
    write_scores(json, score(c, start, diagonal));
    json.end_record();
    std::cerr << c.name << " spectral start alone: " << seconds << " s\n";
  }
  for (const std::string& distance : c.distances) {
    if (!settings.distances.empty() && !settings.distances.count(distance)) continue;
    for (const std::string& prior : settings.priors)
    for (int levels : settings.levels)
    for (int budget : settings.budgets)
    for (int refinement : settings.refinements)
    for (int limit : settings.limits)
    for (int guard : settings.guards)
    for (const std::string& init : settings.inits) {
      if (prior == "articulated" && c.labels.empty()) continue;
      if (prior == "articulated-auto" && init != "spectral") continue;  // its parts come from the spectral start
      if (levels == 1 && refinement != settings.refinements.front()) continue;  // no finer level to refine
      Surface_mesh deformed = c.template_mesh;
      SMM::Matching_options options;
      options.distance = matching_choices::distance_named(distance);
      options.levels = levels;
      if (budget > 0) options.iterations_per_stage = options.spectral_iterations_per_stage = budget;
      if (refinement >= 0) options.refinement_iterations = refinement;
      if (limit >= 0) options.neighbourhood_limit = limit;
      options.initialization = matching_choices::initialization_named(init);
      if (c.use_landmarks)
        for (const auto& [a, b] : c.landmarks)
          options.landmarks.push_back({a, row(c.target.point(Surface_mesh::Vertex_index(std::uint32_t(b))))});
      command_line::Stopwatch clock;
      SMM::Matching_result result;
      std::vector<int> labels = c.labels;
      try {
        if (prior == "articulated-auto")  // no labels given: the parts of the spectral start's motion
          labels = matching_choices::motion_labels(rest, SMF::Discrete_geometry::from_mesh(c.target), options, settings.motion, settings.fit_pose);
        if (prior == "articulated-sdf") labels = SMF::sdf_part_labels(rest);  // no labels given: parts by thickness
        const bool automatic = prior == "articulated-auto" || prior == "articulated-sdf";
        result = matching_choices::with_prior({automatic ? "articulated" : prior, labels, std::nullopt}, rest,
                                              [&](auto& p) {
                                                return SMM::match_meshes(deformed, c.target, p, options,
                                                                         CGAL::parameters::do_self_intersection_tests(guard != 0));
                                              });
      } catch (const SMF::Invalid_input& e) {  // a prior refusing the template (volumetric: not closed, self-intersecting)
        begin("match_meshes", prior, distance);
        json.field("status", "refused");
        json.field("reason", e.what());
        json.end_record();
        std::cerr << c.name << " " << prior << ": refused: " << e.what() << "\n";
        continue;
      }
      const double seconds = clock.seconds();
      begin("match_meshes", prior, distance);
      json.field("levels_requested", levels);
      json.field("iterations_per_stage", options.iterations_per_stage);
      json.field("spectral_iterations_per_stage", options.spectral_iterations_per_stage);
      json.field("refinement_iterations", options.refinement_iterations);
      json.field("neighbourhood_limit", options.neighbourhood_limit);
      json.field("init", init);
      json.field("self_intersection_tests", guard != 0 ? "on" : "off");
      if (prior == "articulated-auto" || prior == "articulated-sdf")
        json.field("parts", *std::max_element(labels.begin(), labels.end()) + 1);
      json.field("initialization_used", matching_choices::initialization_name(result.initialization_used));
      json.field("spectral_seconds", result.spectral_seconds);
      if (std::isfinite(result.spectral_start_distance))
        json.field("coarse_distance_from_spectral_start", result.spectral_start_distance);
      if (std::isfinite(result.plain_start_distance))
        json.field("coarse_distance_from_plain_start", result.plain_start_distance);
      json.field("status", SMF::to_string(result.status));
      json.field("iterations", result.iterations);
      json.field("seconds", seconds);
      command_line::Json per_level = command_line::Json::array();  // coarsest first
      for (const SMM::Matching_level& l : result.levels)
        per_level.push_back({l.template_vertices, l.target_vertices, l.iterations, l.seconds});
      json.field("levels", per_level);
      json.field("preparation_seconds", result.preparation_seconds);
      json.field("correspondence_seconds", result.correspondence_seconds);
      write_scores(json, score(c, deformed, diagonal));
      json.field("self_intersections_created", created_intersections(deformed));
      json.end_record();
      std::cerr << c.name << " " << prior << " " << distance << " init " << init << " guard " << guard << " (used "
                << matching_choices::initialization_name(result.initialization_used) << ") levels " << result.levels.size() << ": "
                << SMF::to_string(result.status) << ", " << result.iterations << " iterations, " << seconds << " s\n";
    }
  }
  if (settings.peer) {
    Surface_mesh deformed = c.template_mesh;
    std::vector<std::pair<Surface_mesh::Vertex_index, Surface_mesh::Point>> landmarks;
    if (c.use_landmarks)
      for (const auto& [a, b] : c.landmarks)
        landmarks.emplace_back(Surface_mesh::Vertex_index(std::uint32_t(a)),
                               c.target.point(Surface_mesh::Vertex_index(std::uint32_t(b))));
    command_line::Stopwatch clock;
    const int updates = arap_icp(deformed, c.target, landmarks);
    const double seconds = clock.seconds();
    begin("arap_icp", "arap", "closest point");
    json.field("iterations", updates);
    json.field("seconds", seconds);
    write_scores(json, score(c, deformed, diagonal));
    json.end_record();
    std::cerr << c.name << " arap_icp: " << updates << " updates, " << seconds << " s\n";
  }
}

// The process's peak resident memory so far (the runs grow, so it is the largest run's).
double peak_resident_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024;  // kilobytes on Linux
}

// Seconds per explicit flow iteration (nearest neighbourhoods, quasi-rigid prior) on remeshed
// armadillo pose pairs of growing size.
void run_scaling(Json_writer& json, const std::vector<int>& limits) {
  const Surface_mesh armadillo = command_line::read_mesh(std::string(CGAL_SAMPLE_MESH_DIR) + "/armadillo.off");
  for (double edge : {0.03, 0.015, 0.008, 0.0055, 0.004}) {
    Surface_mesh tmpl = armadillo;
    SMM::resample(tmpl, edge * SMF::Discrete_geometry::from_mesh(tmpl).bounding_box_diagonal());
    SMM::Pose_pair_options pose;
    pose.remesh_edge_length = 1.1 * edge;
    const Surface_mesh target = SMM::make_pose_pair(
        tmpl, {SMM::Joint_bend{{-52, 65, -20}, {0, 0, -1}, 45}, SMM::Joint_bend{{52, 65, -15}, {0, 0, -1}, -45}}, pose).target;
    for (int limit : limits) {
      SMM::Matching_options options;
      options.levels = 1;
      options.stages = {{4, 0.01}};
      options.iterations_per_stage = 10;
      options.implicit_iterations = 0;
      options.all_pairs_limit = 0;
      options.relative_energy_tolerance = 0;
      if (limit >= 0) options.neighbourhood_limit = limit;
      SMF::Quasi_rigid_prior prior;
      command_line::Stopwatch clock;
      const SMM::Matching_result result = SMM::match_meshes(tmpl, target, prior, options);
      const double seconds = clock.seconds();
      json.begin_record();
      json.field("template_vertices", num_vertices(tmpl));
      json.field("target_vertices", num_vertices(target));
      json.field("neighbourhood_limit", options.neighbourhood_limit);
      json.field("iterations", result.iterations);
      json.field("seconds_per_iteration", seconds / std::max(1, result.iterations));
      // the level's own time (energy, neighbourhoods, steps) without reading and preparation
      json.field("level_seconds_per_iteration", result.levels.front().seconds / std::max(1, result.iterations));
      json.field("preparation_seconds", result.preparation_seconds);
      json.field("peak_resident_megabytes", peak_resident_megabytes());
      json.end_record();
      std::cerr << "scaling: P + Q = " << num_vertices(tmpl) + num_vertices(target) << ", limit "
                << options.neighbourhood_limit << ": " << seconds / std::max(1, result.iterations) << " s per iteration\n";
    }
  }
}

std::set<std::string> split(const std::string& list) {
  std::set<std::string> out;
  std::istringstream is(list);
  for (std::string item; std::getline(is, item, ',');)
    if (!item.empty()) out.insert(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return command_line::run_tool("bench_matching", [&] {
    command_line::Arguments args(
        "bench_matching", "-o RESULTS.json [options]",
        "Matches pose pairs with known correspondence and the bear pair with every prior and\n"
        "distance, and the peer (non-rigid ICP with an ARAP term); writes JSON.",
        {{"cases", "LIST", "hand,hand-cropped,armadillo,man,camel,bear,bear+landmarks (default all), man-28k, armadillo-strong, man-strong; none: the scaling run only"},
         {"priors", "LIST", "default l2,rigid,articulated,isometric,rigid-h1; also articulated-auto (parts from the spectral start's motion), articulated-sdf (parts by CGAL's SDF segmentation)"},
         {"distances", "LIST", "only these distances (default: each case's own)"},
         {"levels", "LIST", "Matching_options::levels to run, e.g. 1,0 (default 0: by size)"},
         {"budgets", "LIST", "Matching_options::iterations_per_stage (and spectral_iterations_per_stage) values to run (default: their defaults)"},
         {"refinements", "LIST", "Matching_options::refinement_iterations values to run (default: its default)"},
         {"neighbourhood-limits", "LIST", "Matching_options::neighbourhood_limit values to run (default: its default)"},
         {"guards", "LIST", "do_self_intersection_tests values to run: 0 off, 1 on (default 0)"},
         {"inits", "LIST", "Matching_options::initialization values to run: plain,spectral (default plain)"},
         {"motion-radius", "R", "articulated-auto: Motion_segmentation_options::neighbourhood_radius"},
         {"motion-tolerance", "T", "articulated-auto: Motion_segmentation_options::tolerance"},
         {"motion-area", "A", "articulated-auto: Motion_segmentation_options::minimum_part_area"},
         {"no-pose-fit", "", "articulated-auto: flow onto the spectral start's images, not onto the parts' fitted pose"},
         {"no-peer", "", "skip the peer"},
         {"no-scaling", "", "skip the scaling run"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return int(command_line::exit_ok);
    }
    if (!args.has("o")) throw command_line::Bad_input("bench_matching: missing -o RESULTS.json");
    Settings settings;
    if (args.has("priors")) {
      const std::set<std::string> p = split(args.get("priors"));
      settings.priors.assign(p.begin(), p.end());
    }
    settings.distances = split(args.get("distances"));
    if (args.has("levels")) {
      settings.levels.clear();
      for (const std::string& l : split(args.get("levels"))) settings.levels.push_back(std::stoi(l));
    }
    if (args.has("budgets")) {
      settings.budgets.clear();
      for (const std::string& b : split(args.get("budgets"))) settings.budgets.push_back(std::stoi(b));
    }
    if (args.has("guards")) {
      settings.guards.clear();
      for (const std::string& g : split(args.get("guards"))) settings.guards.push_back(std::stoi(g));
    }
    if (args.has("neighbourhood-limits")) {
      settings.limits.clear();
      for (const std::string& l : split(args.get("neighbourhood-limits"))) settings.limits.push_back(std::stoi(l));
    }
    if (args.has("refinements")) {
      settings.refinements.clear();
      for (const std::string& r : split(args.get("refinements"))) settings.refinements.push_back(std::stoi(r));
    }
    if (args.has("inits")) {
      settings.inits.clear();
      for (const std::string& i : split(args.get("inits"))) {
        matching_choices::initialization_named(i);  // refuses unknown names before any work
        settings.inits.push_back(i);
      }
    }
    settings.peer = !args.has("no-peer");
    settings.fit_pose = !args.has("no-pose-fit");
    settings.motion.neighbourhood_radius = args.get_double("motion-radius", settings.motion.neighbourhood_radius);
    settings.motion.tolerance = args.get_double("motion-tolerance", settings.motion.tolerance);
    settings.motion.minimum_part_area = args.get_double("motion-area", settings.motion.minimum_part_area);
    const std::set<std::string> wanted = split(args.get("cases"));

    Json_writer json;
    json.begin_array("runs");
    std::vector<Case> cases = pose_cases(wanted);
    for (Case& c : bear_cases(wanted)) cases.push_back(std::move(c));
    for (const Case& c : cases) run_case(c, settings, json);
    if (!args.has("no-scaling")) {
      json.begin_array("scaling");
      run_scaling(json, settings.limits);
    }
    command_line::write_json(args.get("o"), json.document());
    return int(command_line::exit_ok);
  });
}
