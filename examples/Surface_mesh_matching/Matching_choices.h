// The priors and distances of match_meshes by their command-line names, shared by the tool and
// the benchmark.
#ifndef EXAMPLES_MATCHING_CHOICES_H
#define EXAMPLES_MATCHING_CHOICES_H

#include <CGAL/Surface_mesh_flows/L2_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_articulated_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_isometric_prior.h>
#include <CGAL/Surface_mesh_flows/Quasi_rigid_prior.h>
#include <CGAL/Surface_mesh_flows/Rigid_sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Sobolev_prior.h>
#include <CGAL/Surface_mesh_flows/Volumetric_isometric_prior.h>
#include <CGAL/Surface_mesh_flows/sdf_part_labels.h>
#include <CGAL/Surface_mesh_matching/fit_part_motions.h>
#include <CGAL/Surface_mesh_matching/match_meshes.h>
#include <CGAL/Surface_mesh_matching/motion_segmentation.h>

#include "Command_line.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace matching_choices {

namespace SMF = CGAL::Surface_mesh_flows;

namespace SMM = CGAL::Surface_mesh_matching;

inline SMM::Matching_distance distance_named(const std::string& name) {
  if (name == "hausdorff") return SMM::Matching_distance::pseudo_hausdorff;
  if (name == "hausdorff-one-sided") return SMM::Matching_distance::pseudo_hausdorff_one_sided;
  if (name == "l2") return SMM::Matching_distance::pseudo_l2;
  if (name == "l2-one-sided") return SMM::Matching_distance::pseudo_l2_one_sided;
  if (name == "l2-partial-target") return SMM::Matching_distance::pseudo_l2_partial_target;
  throw command_line::Bad_input("unknown --distance '" + name +
                                "' (hausdorff, hausdorff-one-sided, l2, l2-one-sided, l2-partial-target)");
}

inline SMM::Matching_initialization initialization_named(const std::string& name) {
  if (name == "plain") return SMM::Matching_initialization::plain;
  if (name == "spectral") return SMM::Matching_initialization::spectral;
  throw command_line::Bad_input("unknown --init '" + name + "' (plain, spectral)");
}

inline const char* initialization_name(SMM::Matching_initialization i) {
  return i == SMM::Matching_initialization::spectral ? "spectral" : "plain";
}

/// A prior by name, with the part labels (and optionally the part tree) the articulated one needs.
struct Prior_choice {
  std::string name = "rigid";
  std::vector<int> labels;
  std::optional<SMF::Part_segmentation::Tree> part_tree;
  SMF::Volumetric_isometric_options volumetric;  ///< TetGen and stiffness settings (volumetric)
};

inline const char* prior_names() { return "l2, rigid, articulated, isometric, volumetric, h1, rigid-h1"; }

/// Part labels of the template from the near-rigid motions of its spectral start; the match
/// then starts from the articulated pose fitted to the start's images (`fit_part_motions()`),
/// kept in `options.spectral_images`, or from the images themselves when `fit_pose` is false.
inline std::vector<int> motion_labels(const SMF::Discrete_geometry& rest, const SMF::Discrete_geometry& target,
                                      SMM::Matching_options& options,
                                      const SMM::Motion_segmentation_options& segmentation = {}, bool fit_pose = true) {
  options.initialization = SMM::Matching_initialization::spectral;
  options.spectral_images = SMM::spectral_start_positions(rest, target, options);
  std::vector<int> labels = SMM::motion_segmentation(rest, options.spectral_images, segmentation);
  if (fit_pose)
    options.spectral_images = SMM::fit_part_motions(rest, SMF::Part_segmentation(rest, labels), options.spectral_images);
  return labels;
}

/// Builds the chosen prior for the template at rest and returns `run(prior)`.
template <class Run>
auto with_prior(const Prior_choice& choice, const SMF::Discrete_geometry& rest, Run&& run) {
  using command_line::Bad_input;
  const std::string& name = choice.name;
  if (name == "l2") { SMF::L2_prior p; return run(p); }
  if (name == "rigid") { SMF::Quasi_rigid_prior p; return run(p); }
  if (name == "h1") { SMF::Sobolev_prior<> p(1e-2); return run(p); }
  if (name == "rigid-h1") { SMF::Rigid_sobolev_prior<> p; return run(p); }
  if (name == "isometric") { SMF::Quasi_isometric_prior<> p; return run(p); }
  if (name == "articulated") {
    if (choice.labels.empty()) throw Bad_input("--prior articulated needs --segmentation LABELS");
    SMF::Quasi_articulated_prior p(choice.part_tree ? SMF::Part_segmentation(rest, choice.labels, *choice.part_tree)
                                                    : SMF::Part_segmentation(rest, choice.labels));
    return run(p);
  }
  if (name == "volumetric") {
    SMF::Volumetric_isometric_prior p(rest, choice.volumetric);
    return run(p);
  }
  throw Bad_input("unknown --prior '" + name + "' (" + prior_names() + ")");
}

}  // namespace matching_choices

#endif
