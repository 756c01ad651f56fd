// match_cortex: maps a template cortical surface onto a subject (partial flattening, the
// pseudo-Hausdorff flow under the rigid + H1 prior, correspondence through the flattened
// surfaces) and carries labels between them; with no arguments, a demo on a synthetic folded
// surface and a warped copy with known correspondence.
#include <CGAL/Cortical_surface_matching/cortical_metrics.h>
#include <CGAL/Cortical_surface_matching/folded_sphere.h>
#include <CGAL/Cortical_surface_matching/label_boundary.h>
#include <CGAL/Cortical_surface_matching/match_cortical_surfaces.h>
#include <CGAL/Cortical_surface_matching/transfer_fields.h>
#include <CGAL/Cortical_surface_matching/IO/freesurfer_io.h>
#include <CGAL/Cortical_surface_matching/IO/gifti_io.h>
#include <CGAL/Cortical_surface_matching/IO/read_cortical_data.h>
#include <CGAL/Cortical_surface_matching/IO/repair_surface.h>
#include <CGAL/Cortical_surface_matching/IO/text_io.h>
#include <CGAL/Surface_mesh_matching/IO/vertex_files.h>

#include "Command_line.h"
#include "Json_report.h"
#include "Mesh_io.h"

#include <filesystem>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace CSM = CGAL::Cortical_surface_matching;
namespace SMF = CGAL::Surface_mesh_flows;
namespace SMM_IO = CGAL::Surface_mesh_matching::IO;
namespace SMM = CGAL::Surface_mesh_matching;
using namespace command_line;

namespace {
// A default for --help, as short as it reads (1e-4, not 0.000100).
std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

struct Surface {
  std::string name;
  SMF::Vertex_matrix V;
  SMF::Face_matrix F;
  std::vector<int> labels;  // empty without a label file
  CSM::IO::Label_table label_table;  // names and colours, when the label file has them
};

// Reads a surface in any format of the cortical readers (FreeSurfer, GIfTI, mz3, MNI obj,
// OFF/PLY/OBJ; gzipped or not) and its labels (.annot, GIfTI label, .label, mz3, text), and
// repairs what real surfaces carry (misoriented faces, zero-area faces from coincident
// vertices) with a warning for each repair or tolerated problem (an open surface among them:
// the volume-controlled flattening then refuses it).
// Labels below 0 (no label in an annotation) count as 0, the unknown label left out of Dice.
// first > 0 keeps vertices [0, first) and their faces (one hemisphere of a CIVET surface); the
// label file then needs at least that many values (the whole file's, or the kept vertices'),
// of which the first are kept.
Surface read_surface(const std::string& path, const std::string& labels_path, bool quiet, std::size_t first) {
  Surface s;
  s.name = path;
  CSM::IO::Surface surface;
  CSM::IO::Repair_report repairs;
  try {
    surface = CSM::IO::read_surface(path);
    if (first > 0) surface = CSM::IO::first_vertices(surface, first);
    repairs = CSM::IO::repair_surface(surface, CSM::IO::Repair_options(), path);
  } catch (const SMF::Invalid_input& e) {  // the readers' messages name the file, first_vertices' not
    throw Bad_input(first > 0 && std::string(e.what()).rfind("first_vertices", 0) == 0 ? path + ": " + e.what()
                                                                                        : std::string(e.what()));
  }
  if (!quiet)
    for (const std::string& message : repairs.messages) std::cerr << "warning: " << message << "\n";  // it names the file
  s.V = std::move(surface.vertices);
  s.F = std::move(surface.faces);
  try {
    SMF::extract_mesh_matrices(CSM::internal::mesh_from_matrices(s.V, s.F, path), s.V, s.F);
  } catch (const SMF::Invalid_input& e) {
    throw Bad_input(path + ": " + e.what());
  }
  if (!labels_path.empty()) {
    CSM::IO::Per_vertex_options options;
    options.expected_vertices = repairs.input_vertices;
    CSM::IO::Labels labels;
    try {
      options.first_values = first;  // 0: all
      labels = CSM::IO::read_labels(labels_path, options);
    } catch (const SMF::Invalid_input& e) {
      throw Bad_input(std::string(e.what()) + " (" + path + ")");
    }
    s.labels = std::move(labels.values);
    s.label_table = std::move(labels.table);
    // a vertex the orientation duplicated (a pinched surface) takes its original's label
    for (const auto& [added, original] : repairs.duplicated_vertices) {
      if (s.labels.size() <= std::size_t(added)) s.labels.resize(std::size_t(added) + 1, 0);
      s.labels[std::size_t(added)] = s.labels[std::size_t(original)];
    }
    for (int& l : s.labels) l = std::max(l, 0);
  }
  return s;
}

SMF::Vertex_matrix rows_of(const SMF::Vertex_matrix& X, const std::vector<int>& rows) {
  SMF::Vertex_matrix out(Eigen::Index(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) out.row(Eigen::Index(k)) = X.row(rows[k]);
  return out;
}

// Template curves: one curve a line, template vertex indices. Subject curves: the same number of
// lines, each either subject vertex indices or "xyz x1 y1 z1 x2 y2 z2 ..." (points on the subject).
std::vector<CSM::Curve_pair> read_curves(const std::string& template_path, const std::string& subject_path,
                                         const Surface& S, const Surface& T, double weight) {
  const std::vector<SMM_IO::Curve_line> a = SMM_IO::read_curves(template_path, std::size_t(S.V.rows()));
  const std::vector<SMM_IO::Curve_line> b = SMM_IO::read_curves(subject_path, std::size_t(T.V.rows()), true);
  if (a.size() != b.size())
    throw Bad_input(template_path + " has " + std::to_string(a.size()) + " curves but " + subject_path + " has " +
                    std::to_string(b.size()) + " (one curve a line, in the same order)");
  std::vector<CSM::Curve_pair> curves;
  for (std::size_t k = 0; k < a.size(); ++k) {
    CSM::Curve_pair c;
    c.weight = weight;
    c.template_vertices = a[k].vertices;
    c.subject_points = b[k].vertices.empty() ? b[k].points : rows_of(T.V, b[k].vertices);
    curves.push_back(std::move(c));
  }
  return curves;
}

// "a:b,c:d": the boundary of labels a and b on each surface.
std::vector<CSM::Curve_pair> curves_from_labels(const std::string& pairs, const Surface& S, const Surface& T, double weight) {
  if (S.labels.empty() || T.labels.empty())
    throw Bad_input("--curves-from-labels needs --template-labels and --subject-labels");
  std::vector<CSM::Curve_pair> curves;
  std::istringstream is(pairs);
  for (std::string pair; std::getline(is, pair, ',');) {
    int a = 0, b = 0;
    char colon = 0, rest = 0;
    std::istringstream ps(pair);
    if (!(ps >> a >> colon >> b) || colon != ':' || (ps >> rest))
      throw Bad_input("--curves-from-labels: '" + pair + "' is not a label pair a:b");
    CSM::Curve_pair c;
    c.weight = weight;
    try {
      c.template_vertices = CSM::label_boundary(S.F, S.labels, a, b);
    } catch (const SMF::Invalid_input& e) {
      throw Bad_input("--curves-from-labels: on the template " + S.name + ": " + e.what());
    }
    try {
      c.subject_points = rows_of(T.V, CSM::label_boundary(T.F, T.labels, a, b));
    } catch (const SMF::Invalid_input& e) {
      throw Bad_input("--curves-from-labels: on the subject " + T.name + ": " + e.what());
    }
    curves.push_back(std::move(c));
  }
  if (curves.empty()) throw Bad_input("--curves-from-labels: no label pair given");
  return curves;
}

// "template_vertex subject_vertex" lines.
std::vector<CGAL::Surface_mesh_matching::Landmark> read_landmarks(const std::string& path, const Surface& S, const Surface& T) {
  std::vector<CGAL::Surface_mesh_matching::Landmark> out;
  for (const auto& [s, t] : SMM_IO::read_vertex_pairs(path, std::size_t(S.V.rows()), std::size_t(T.V.rows()), "subject"))
    out.push_back({s, T.V.row(t)});
  return out;
}

Json dice_json(const CSM::Dice_scores& d) {
  Json per = Json::object();
  for (const auto& [label, v] : d.per_label) per[std::to_string(label)] = v;
  return Json{{"mean", d.mean}, {"per_label", per}};
}

struct Settings {
  CSM::Cortical_matching_options options;
  std::vector<CSM::Curve_pair> curves;
  bool quiet = false;
  bool self_intersection_tests = false;
  std::string curve_pairs;  // --curves-from-labels (the demo's curves)
};

// Matches, returns the report (and the match).
Json run(const Surface& S, const Surface& T, Settings& settings, CSM::Cortical_match& match) {
  Progress_bar bar("matching", settings.quiet);
  int steps = 0;
  const int expected = int(settings.options.matching.stages.size()) * settings.options.matching.iterations_per_stage +
                       settings.options.matching.final_iterations;
  auto visitor = [&](const SMF::Flow_step& s) {
    std::ostringstream text;
    text << "energy " << std::setprecision(5) << s.energy;
    bar.update(std::min(1.0, double(++steps) / expected), text.str());
    return true;
  };
  Stopwatch clock;
  try {
    const CSM::internal::Mesh sm = CSM::internal::mesh_from_matrices(S.V, S.F, S.name),
                              tm = CSM::internal::mesh_from_matrices(T.V, T.F, T.name);
    match = CSM::match_cortical_surfaces(sm, tm, settings.curves, settings.options,
                                          CGAL::parameters::visitor(visitor).do_self_intersection_tests(
                                              settings.self_intersection_tests));
  } catch (const SMF::Invalid_input& e) {
    throw Bad_input(std::string("match_cortex: ") + e.what());
  }
  bar.finish();
  const double seconds = clock.seconds();
  if (match.failed()) throw Failure("match_cortex: the flow failed (" + std::string(SMF::to_string(match.status)) + ")");

  Json report;
  report["template"] = S.name;
  report["subject"] = T.name;
  report["template_vertices"] = S.V.rows();
  report["subject_vertices"] = T.V.rows();
  report["flatten"] = settings.options.flatten;
  report["rigid_penalty"] = settings.options.rigid_penalty;
  report["smoothness"] = settings.options.smoothness;
  report["refinement_smoothness"] = settings.options.refinement_smoothness;
  report["status"] = SMF::to_string(match.status);
  report["iterations"] = match.iterations;
  report["seconds"] = {{"flattening", match.flattening_seconds},
                       {"matching", match.matching_seconds},
                       {"mapping", match.mapping_seconds},
                       {"total", seconds},
                       {"cpu", double(std::clock()) / CLOCKS_PER_SEC}};  // all threads, reading included
  // where the matching's time goes: hierarchies, each level coarsest first, the refinement
  Json levels = Json::array();
  for (const SMM::Matching_level& l : match.matching.levels)
    levels.push_back({{"template_vertices", l.template_vertices}, {"subject_vertices", l.target_vertices},
                      {"iterations", l.iterations}, {"seconds", l.seconds}});
  report["matching_stages"] = {{"hierarchies_seconds", match.matching.preparation_seconds},
                               {"levels", levels},
                               {"refinement_iterations", match.matching.final_phase.iterations}};
  const CSM::Surface_distances before = CSM::surface_distances(S.V, S.F, T.V, T.F);
  const CSM::Surface_distances after = CSM::surface_distances(match.mapped, S.F, T.V, T.F);
  const CSM::Surface_distances flattened =
      CSM::surface_distances(match.deformed_template, S.F, match.flattened_subject, T.F);
  report["hausdorff_before"] = before.hausdorff;
  report["mean_distance_before"] = before.mean;
  report["hausdorff_after"] = after.hausdorff;
  report["mean_distance_after"] = after.mean;
  report["flattened_hausdorff_after"] = flattened.hausdorff;
  report["flattened_mean_distance_after"] = flattened.mean;
  if (!S.labels.empty() && !T.labels.empty()) {
    // before: each template vertex takes the label at its closest subject point (no registration)
    const std::vector<CSM::Surface_point> unregistered = CSM::locate_points(S.V, T.V, T.F);
    report["dice_before"] = dice_json(CSM::dice_scores(S.labels, CSM::transfer_labels(unregistered, T.labels)));
    report["dice_after"] = dice_json(CSM::dice_scores(S.labels, CSM::transfer_labels(match.on_subject, T.labels)));
    report["dice_subject_after"] =
        dice_json(CSM::dice_scores(T.labels, CSM::transfer_labels_to_subject(match.mapped, S.F, S.labels, T.V)));
  }
  if (!settings.curves.empty()) {
    double b = 0, a = 0;
    for (const CSM::Curve_pair& c : settings.curves) {
      b += CSM::mean_curve_distance(rows_of(S.V, c.template_vertices), c.subject_points) / double(settings.curves.size());
      a += CSM::mean_curve_distance(rows_of(match.mapped, c.template_vertices), c.subject_points) /
           double(settings.curves.size());
    }
    report["curves"] = settings.curves.size();
    report["mean_curve_distance_before"] = b;
    report["mean_curve_distance_after"] = a;
  }
  return report;
}

// OUT by extension: GIfTI (.gii), FreeSurfer binary (.white, .pial, .surf, ... or no
// extension), else any mesh format of CGAL.
void write_output(const std::string& path, const SMF::Vertex_matrix& V, const SMF::Face_matrix& F) {
  const std::string extension = std::filesystem::path(path).extension().string();
  CSM::IO::Surface surface{V, F};
  try {
    if (extension == ".gii" || (extension == ".gz" && path.size() > 7 && path.compare(path.size() - 7, 7, ".gii.gz") == 0))
      return CSM::IO::write_gifti_surface(path, surface);
    if (extension.empty() || extension == ".white" || extension == ".pial" || extension == ".surf" ||
        extension == ".sphere" || extension == ".inflated" || extension == ".midthickness")
      return CSM::IO::write_freesurfer_surface(path, surface);
  } catch (const SMF::Invalid_input& e) {
    throw Failure(e.what());
  }
  write_mesh(path, CSM::internal::mesh_from_matrices(V, F, path));
}

// Transferred labels by extension: FreeSurfer .annot and GIfTI label files carry the subject's
// label table (or a generated one), anything else is text with one label per line.
void write_labels(const std::string& path, const std::vector<int>& values, const Surface& from) {
  CSM::IO::Labels labels;
  labels.values = values;
  labels.table = from.label_table;
  const std::string extension = std::filesystem::path(path).extension().string();
  try {
    if (extension == ".annot" || extension == ".gii") {
      if (labels.table.entries.empty()) labels.table = CSM::IO::make_label_table(values);
      if (extension == ".annot") return CSM::IO::write_freesurfer_annot(path, labels);
      return CSM::IO::write_gifti_labels(path, labels);
    }
    CSM::IO::write_text_labels(path, values);
  } catch (const SMF::Invalid_input& e) {
    throw Failure(e.what());
  }
}

// The options of the flags (those that do not need the surfaces).
Settings settings_of(const Arguments& args) {
  Settings settings;
  settings.quiet = args.has("quiet");
  CSM::Cortical_matching_options& o = settings.options;
  o.flatten = !args.has("no-flatten");
  const long steps = args.get_int("flatten-steps", o.flattening.steps);
  if (steps < 1) throw Bad_input("match_cortex: --flatten-steps must be >= 1");
  o.flattening.steps = int(steps);
  o.flattening.time_step = args.get_double("flatten-time-step", o.flattening.time_step);
  if (!(o.flattening.time_step > 0)) throw Bad_input("match_cortex: --flatten-time-step must be positive");
  o.flattening.volume_control = args.get_double("volume-control", o.flattening.volume_control);
  if (!(o.flattening.volume_control > 0 && o.flattening.volume_control <= 1))
    throw Bad_input("match_cortex: --volume-control must be in (0, 1]");
  const long levels = args.get_int("levels", 0);
  if (levels < 0) throw Bad_input("match_cortex: --levels must be >= 0 (0 chooses by size)");
  o.matching.levels = int(levels);
  const long iterations = args.get_int("iterations", o.matching.iterations_per_stage);
  if (iterations < 1) throw Bad_input("match_cortex: --iterations must be positive");
  o.matching.iterations_per_stage = int(iterations);
  const long refinement = args.get_int("refinement-iterations", o.matching.final_iterations);
  if (refinement < 0) throw Bad_input("match_cortex: --refinement-iterations must be >= 0");
  o.matching.final_iterations = int(refinement);
  const long level_iterations = args.get_int("level-iterations", o.matching.refinement_iterations);
  if (level_iterations < 0) throw Bad_input("match_cortex: --level-iterations must be >= 0");
  o.matching.refinement_iterations = int(level_iterations);
  auto positive = [&](const char* flag, double value) {
    const double v = args.get_double(flag, value);
    if (!(v > 0)) throw Bad_input(std::string("match_cortex: --") + flag + " must be positive");
    return v;
  };
  o.rigid_penalty = positive("rigid-penalty", o.rigid_penalty);
  o.smoothness = positive("smoothness", o.smoothness);
  o.refinement_smoothness = positive("refinement-smoothness", o.refinement_smoothness);
  o.refactorization_tolerance = args.get_double("refactorization-tolerance", o.refactorization_tolerance);
  if (!(o.refactorization_tolerance >= 0)) throw Bad_input("match_cortex: --refactorization-tolerance must be >= 0");
  settings.self_intersection_tests = args.has("self-intersection-tests");
  settings.curve_pairs = args.get("curves-from-labels");
  return settings;
}

int run_demo(Settings settings) {
  CSM::Folded_sphere_options fo;
  const CSM::Folded_sphere folded = CSM::make_folded_sphere(fo);
  Surface S{"folded sphere", folded.positions, folded.faces, folded.labels};
  Surface T{"its warped copy", CSM::warped(folded.positions, 8, 3, 1.5, 120), folded.faces, folded.labels};
  std::cout << "Demo: a synthetic folded surface (" << S.V.rows() << " vertices, " << fo.grooves
            << " grooves, radius " << fo.radius << ") and a copy rotated by 8 degrees, translated by 3 and\n"
               "warped by a smooth field of amplitude 1.5; vertex i of the copy is where vertex i went.\n\n";
  if (!settings.curve_pairs.empty()) settings.curves = curves_from_labels(settings.curve_pairs, S, T, 1.0);
  CSM::Cortical_match match;
  Json report = run(S, T, settings, match);
  report["mean_vertex_error_before"] = (S.V - T.V).rowwise().norm().mean();
  report["mean_vertex_error_after"] = (match.mapped - T.V).rowwise().norm().mean();
  std::cout << json_text(report);
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  return run_tool("match_cortex", [&] {
    Arguments args(
        "match_cortex", "TEMPLATE SUBJECT -o OUT [options]   (no arguments: run the built-in demo)",
        "Maps the template cortical surface onto the subject: both are partially flattened by\n"
        "implicit mean-curvature fairing, the flattened template flows onto the flattened subject\n"
        "(pseudo-Hausdorff distance, rigid + H1 prior, coarse to fine, then plain H1 with the curve\n"
        "constraints), and each template vertex is carried to the subject through its closest point\n"
        "on the flattened subject. OUT is the template mapped onto the subject (the template's\n"
        "connectivity). Surfaces: FreeSurfer (lh.white, ...), GIfTI (.gii), mz3, MNI .obj, OFF, PLY,\n"
        "OBJ, gzipped or not; misoriented faces and zero-area faces are repaired with a warning. OUT:\n"
        ".gii, FreeSurfer (no extension, .white, .pial, ...) or OFF/PLY/OBJ/STL. Labels: FreeSurfer\n"
        ".annot or .label, GIfTI label, mz3, or text with one integer per line in vertex order\n"
        "(0 and no label = unknown/medial wall, left out of Dice).",
        {{"template-labels", "FILE", "labels of the template's vertices (for Dice, --curves-from-labels)"},
         {"subject-labels", "FILE", "labels of the subject's vertices (for Dice, --transfer, --curves-from-labels)"},
         {"template-curves", "FILE", "one curve a line: template vertex indices (with --subject-curves)"},
         {"subject-curves", "FILE", "one curve a line, same order: subject vertex indices, or 'xyz x y z x y z ...'"},
         {"curves-from-labels", "A:B,...", "curves = the vertices labelled A next to label B, on both surfaces"},
         {"curve-weight", "W", "weight of each curve term relative to the surface distance (default 0.1)"},
         {"landmarks", "FILE", "'template_vertex subject_vertex' lines"},
         {"first-vertices", "N", "keep the subject's vertices 0..N-1 and their faces (e.g. 40962: the left hemisphere of a CIVET brain-surface.obj)"},
         {"template-first-vertices", "N", "the same for the template"},
         {"no-flatten", "", "match the surfaces themselves, without partial flattening"},
         {"flatten-steps", "N", "implicit fairing steps of the flattening (default 1)"},
         {"flatten-time-step", "T", "step of the flattening relative to the area (default 1e-4)"},
         {"volume-control", "L", "lambda of the volume-controlled flattening, (0, 1] (default 1e-6; 1: plain fairing, for open surfaces)"},
         {"levels", "N", "coarse-to-fine levels, the input included (default 0: by size; 1: input only)"},
         {"iterations", "N", "explicit steps per continuation stage on the coarsest level (default 100)"},
         {"level-iterations", "N", "explicit rigid + H1 steps on each finer level of the match (default " +
                                       std::to_string(CSM::Cortical_matching_options().matching.refinement_iterations) + ")"},
         {"refinement-iterations", "N", "explicit H1 steps on the full surfaces after the match (default 30)"},
         {"rigid-penalty", "L", "lR of the match's rigid + H1 prior, < 1 favours rigid motion (default " + number(CSM::Cortical_matching_options().rigid_penalty) + ")"},
         {"smoothness", "L", "lambda of the match's H1 part, relative to the area (default " + number(CSM::Cortical_matching_options().smoothness) + ")"},
         {"refinement-smoothness", "L", "lambda of the refinement's H1 prior (default " + number(CSM::Cortical_matching_options().refinement_smoothness) + ")"},
         {"refactorization-tolerance", "R", "keep the priors' factored metric while it changes by at most R (default 0.05; 0: every step)"},
         {"self-intersection-tests", "", "refuse flow steps that make the flattened template self-intersect"},
         {"report", "FILE", "write the JSON report there too"},
         {"transfer", "FILE", "write the subject's labels carried to the template (.annot, .gii, else text)"},
         {"transfer-to-subject", "FILE", "write the template's labels carried to the subject, each subject vertex read on the mapped template (.annot, .gii, else text)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return int(exit_ok);
    }
    Settings settings = settings_of(args);
    if (args.positional().empty() && !args.has("o")) return run_demo(settings);
    if (args.positional().size() != 2) throw Bad_input("match_cortex: expected TEMPLATE and SUBJECT (see --help)");
    if (!args.has("o")) throw Bad_input("match_cortex: missing -o OUT");
    if (args.has("template-curves") != args.has("subject-curves"))
      throw Bad_input("match_cortex: --template-curves and --subject-curves go together");
    if (args.has("template-curves") && args.has("curves-from-labels"))
      throw Bad_input("match_cortex: give curves either as files or by --curves-from-labels, not both");
    if (args.has("transfer") && !args.has("subject-labels"))
      throw Bad_input("match_cortex: --transfer needs --subject-labels");
    if (args.has("transfer-to-subject") && !args.has("template-labels"))
      throw Bad_input("match_cortex: --transfer-to-subject needs --template-labels");
    auto first_vertices = [&](const std::string& flag) {
      const long n = args.get_int(flag, 0);
      if (n < 0) throw Bad_input("match_cortex: --" + flag + " must be >= 0");
      return std::size_t(n);
    };
    const Surface S = read_surface(args.positional()[0], args.get("template-labels"), args.has("quiet"),
                                   first_vertices("template-first-vertices"));
    const Surface T = read_surface(args.positional()[1], args.get("subject-labels"), args.has("quiet"),
                                   first_vertices("first-vertices"));
    CSM::Cortical_matching_options& o = settings.options;

    const double curve_weight = args.get_double("curve-weight", CSM::Curve_pair().weight);
    if (!(curve_weight > 0)) throw Bad_input("match_cortex: --curve-weight must be positive");
    if (args.has("template-curves"))
      settings.curves = read_curves(args.get("template-curves"), args.get("subject-curves"), S, T, curve_weight);
    if (args.has("curves-from-labels")) settings.curves = curves_from_labels(args.get("curves-from-labels"), S, T, curve_weight);
    if (args.has("landmarks")) o.matching.landmarks = read_landmarks(args.get("landmarks"), S, T);
    CSM::Cortical_match match;
    const Json report = run(S, T, settings, match);
    write_output(args.get("o"), match.mapped, S.F);
    if (args.has("transfer")) write_labels(args.get("transfer"), CSM::transfer_labels(match.on_subject, T.labels), T);
    if (args.has("transfer-to-subject"))
      write_labels(args.get("transfer-to-subject"), CSM::transfer_labels_to_subject(match.mapped, S.F, S.labels, T.V), S);
    if (args.has("report")) write_json(args.get("report"), report);
    std::cout << json_text(report);
    return int(exit_ok);
  });
}
