// make_pose_pair: a mesh bent at joints (ground truth, same connectivity as the input) and a
// resampled, optionally cropped copy of it (target), for testing shape matching.
#include <CGAL/Surface_mesh_matching/pose_pair.h>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "Command_line.h"
#include "Mesh_io.h"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace SMM = CGAL::Surface_mesh_matching;
using namespace command_line;

namespace {

// The comma-separated numbers of option --name, exactly `count` of them.
std::vector<double> numbers(const Arguments& args, const std::string& name, const std::string& text,
                            std::size_t count) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(args.to_double(item, "--" + name));
  if (values.size() != count || (!text.empty() && text.back() == ','))
    throw Bad_input("make_pose_pair: --" + name + " expects " + std::to_string(count) +
                    " comma-separated numbers, got '" + text + "'");
  return values;
}

std::vector<SMM::Joint_bend> parse_bends(const Arguments& args) {
  const std::vector<std::string> bends = args.all("bend"), axes = args.all("axis");
  if (bends.empty())
    throw Bad_input("make_pose_pair: no --bend given (at least one \"px,py,pz,nx,ny,nz,deg\")");
  if (!axes.empty() && axes.size() != bends.size())
    throw Bad_input("make_pose_pair: " + std::to_string(axes.size()) + " --axis for " +
                    std::to_string(bends.size()) + " --bend (give one per bend, or \"auto\")");
  std::vector<SMM::Joint_bend> result;
  for (std::size_t k = 0; k < bends.size(); ++k) {
    const std::vector<double> b = numbers(args, "bend", bends[k], 7);
    SMM::Joint_bend bend;
    bend.point = Eigen::Vector3d(b[0], b[1], b[2]);
    bend.normal = Eigen::Vector3d(b[3], b[4], b[5]);
    bend.degrees = b[6];
    if (!axes.empty() && axes[k] != "auto") {
      const std::vector<double> a = numbers(args, "axis", axes[k], 3);
      bend.axis = Eigen::Vector3d(a[0], a[1], a[2]);
    }
    result.push_back(bend);
  }
  return result;
}

void write_labels(const std::string& path, const std::vector<int>& labels) {
  std::ofstream out(path);
  for (int label : labels) out << label << "\n";
  if (!out) throw Failure("make_pose_pair: cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  return run_tool("make_pose_pair", [&] {
    SMM::Pose_pair_options options;
    Arguments args(
        "make_pose_pair", "INPUT -o TARGET --ground-truth GT --bend \"px,py,pz,nx,ny,nz,deg\"... [options]",
        "Bends a triangle mesh at one or more joints with as-rigid-as-possible deformation and\n"
        "writes the ground truth GT (INPUT's connectivity and vertex order in the new pose) and\n"
        "the target TARGET (the new pose, optionally remeshed and cropped, vertices reordered).\n"
        "A bend: the plane through p with normal n; the part of the mesh beyond the plane (the\n"
        "connected part holding the plane's cross-section nearest p) is rotated by deg degrees\n"
        "about an axis through p, a band around the plane deforms freely, the rest stays fixed.\n"
        "Coordinates are those of INPUT. Reads and writes OFF, OBJ, PLY, STL, ...",
        {{"ground-truth", "GT", "write the ground truth (required)"},
         {"bend", "BEND", "\"px,py,pz,nx,ny,nz,deg\": a joint bend (INPUT coordinates); repeat\n"
          "                              for several, applied in order (required)"},
         {"axis", "\"ax,ay,az\"|auto", "rotation axis of the matching --bend (one per bend); default:\n"
          "                              the widest direction of the band's cross-section"},
         {"band", "W", "width of the free band around each plane, relative to the\n"
          "                              bounding-box diagonal (default " +
                           std::to_string(options.band_width).substr(0, 4) + ")"},
         {"iterations", "N", "maximum ARAP iterations per bend (default " +
                                 std::to_string(options.arap_iterations) + ")"},
         {"remesh", "EDGE_LENGTH", "remesh the target isotropically, edge length relative to the\n"
          "                              bounding-box diagonal (default 0: keep the sampling)"},
         {"labels", "LABELS", "write the part labels: one integer per INPUT vertex, one per line\n"
          "                              (0 = rest, k = the handle side of the k-th bend)"},
         {"crop", "\"cx,cy,cz,r\"", "remove the target's faces touching this ball, in the new\n"
          "                              pose's coordinates (a partial scan)"},
         {"seed", "S", "seed of the target's vertex order (default 1; 0 keeps INPUT's order)"}});
    args.parse(argc, argv);
    if (args.help_requested()) {
      args.print_help(std::cout);
      return int(exit_ok);
    }
    if (args.positional().size() != 1)
      throw Bad_input("make_pose_pair: expected one INPUT mesh (see --help)");
    if (!args.has("o")) throw Bad_input("make_pose_pair: missing -o TARGET");
    if (!args.has("ground-truth")) throw Bad_input("make_pose_pair: missing --ground-truth GT");
    const std::string input = args.positional()[0];
    const std::vector<SMM::Joint_bend> bends = parse_bends(args);
    options.band_width = args.get_double("band", options.band_width);
    options.remesh_edge_length = args.get_double("remesh", options.remesh_edge_length);
    const long iterations = args.get_int("iterations", options.arap_iterations);
    if (iterations < 1 || iterations > 100000)
      throw Bad_input("make_pose_pair: --iterations must be in [1, 100000]");
    options.arap_iterations = static_cast<unsigned int>(iterations);
    const long seed = args.get_int("seed", options.seed);
    if (seed < 0 || seed > 4294967295L) throw Bad_input("make_pose_pair: --seed must be in [0, 2^32)");
    options.seed = static_cast<unsigned int>(seed);
    if (args.has("crop")) {
      const std::vector<double> c = numbers(args, "crop", args.get("crop"), 4);
      options.crop = SMM::Crop_region::ball(Eigen::Vector3d(c[0], c[1], c[2]), c[3]);
    }

    const Surface_mesh mesh = read_mesh(input);
    Progress_bar bar("make_pose_pair", args.has("quiet"));
    Stopwatch clock;
    SMM::Pose_pair<Surface_mesh> pair;
    try {
      pair = SMM::make_pose_pair(mesh, bends, options, [&](const std::string& stage, double fraction) {
        bar.update(fraction, stage);
      });
    } catch (const SMM::Invalid_input& e) {
      throw Bad_input(input + ": " + e.what());
    }
    bar.finish();
    write_mesh(args.get("o"), pair.target);
    write_mesh(args.get("ground-truth"), pair.ground_truth);
    if (args.has("labels")) write_labels(args.get("labels"), pair.labels);

    std::cout << std::setprecision(6) << input << ": " << num_vertices(mesh) << " vertices\n";
    for (std::size_t k = 0; k < pair.bends.size(); ++k) {
      const SMM::Joint_bend& b = pair.bends[k];
      std::cout << "bend " << k + 1 << ": " << b.degrees << " degrees about axis ("
                << b.axis->transpose() << ") through (" << b.point.transpose() << "), "
                << std::count(pair.labels.begin(), pair.labels.end(), int(k) + 1)
                << " vertices labelled " << k + 1 << "\n";
    }
    const bool self_intersects = CGAL::Polygon_mesh_processing::does_self_intersect(pair.ground_truth);
    std::cout << "ground truth: " << args.get("ground-truth") << " (" << num_vertices(pair.ground_truth)
              << " vertices" << (self_intersects ? ", self-intersecting: reduce the angles" : "")
              << ")\ntarget: " << args.get("o") << " (" << num_vertices(pair.target)
              << " vertices, " << num_faces(pair.target) << " faces" << ", "
              << (CGAL::is_closed(pair.target) ? "closed" : "open") << ")\n"
              << "seconds: " << clock.seconds() << "\n";
    return int(exit_ok);
  });
}
