// SPDX-License-Identifier: LGPL-3.0-or-later
// The machinery shared by the pseudo-Hausdorff and pseudo-L2 energies: soft nearest-point sums
// f_i, g_j between a moving vertex set X and a fixed one Y, over all pairs or over nearest
// neighbourhoods, and the accumulation of their differentials.
#ifndef CGAL_SURFACE_MESH_MATCHING_INTERNAL_SOFT_CORRESPONDENCE_H
#define CGAL_SURFACE_MESH_MATCHING_INTERNAL_SOFT_CORRESPONDENCE_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>
#include <CGAL/Surface_mesh_matching/Distance_options.h>
#include <CGAL/Surface_mesh_matching/internal/Trilinear_grid.h>
#include <CGAL/Surface_mesh_matching/internal/parallel_for.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CGAL {
namespace Surface_mesh_matching {
namespace internal {

using Surface_mesh_flows::Discrete_geometry;
using Surface_mesh_flows::Vector;
using Surface_mesh_flows::Vertex_matrix;

/// Smoothed pointwise Gaussian curvature ((1 - beta) Id + beta h^2 K) K_G, made dimensionless
/// by scale^2 (K = M^-1 L_d, h^2 = mean vertex area).
inline Vector dimensionless_curvature(const Discrete_geometry& g, double beta, double scale) {
  const Vector KG = g.gaussian_curvature();
  const double h2 = g.area() / double(g.number_of_vertices());
  const Vector smoothed =
      (1 - beta) * KG + beta * h2 * g.mass().cwiseInverse().asDiagonal() * (g.cotangent_laplacian() * KG);
  return smoothed * scale * scale;
}

/// Numerically safe accumulation of log(sum exp(t_k)).
struct Log_sum {
  double max = -std::numeric_limits<double>::infinity(), sum = 0;
  void add(double t) {
    if (t == -std::numeric_limits<double>::infinity()) return;
    if (t <= max) {
      sum += std::exp(t - max);
    } else {
      sum = sum * std::exp(max - t) + 1;
      max = t;
    }
  }
  double value() const { return sum > 0 ? max + std::log(sum) : -std::numeric_limits<double>::infinity(); }
};

/// Coordinates are divided by the target's bounding-box diagonal s, so that the sums are
/// evaluated on O(1) numbers at any scale; the sums of powers d^-alpha are returned as
/// logarithms, computed with plain products where they cannot overflow and by log-sum-exp
/// otherwise (large alpha with small eps).
///   f_i = sum_{j in N(i)} nu_ij d_ij^-alpha,  nu_ij = M^Y_jj / (area of N(i))
///   g_j = sum_{i in N(j)} mu_ji d_ij^-alpha,  mu_ji = M^X_ii / (area of N(j))
/// with N = all vertices of the other set (all_pairs) or the padded nearest neighbourhood. A
/// one-sided distance (`Distance_sides`) takes only one of the sums: the other is not evaluated.
///
/// Precomputed grid (`Distance_options::precomputed_grid`, template to target only): f and its
/// gradient sums depend on the point x alone, so they are sampled once, at the nodes p of a
/// regular grid around Y, as
///   phi(p) = f(p)^(-1/(2 alpha))                     (a soft distance to Y, Lipschitz ~ 1)
///   grad phi(p) = phi(p) sum_{j in N(p)} nu_pj d_pj^-(alpha+1) (p - y_j) / f(p)
///   H(p) = sum_{j in N(p)} nu_pj d_pj^-(alpha+1) / f(p)  (the stiffness of the linearization)
/// and interpolated trilinearly at the template's vertices (x outside the grid: evaluated
/// exactly). The gradient field is interpolated rather than the interpolated phi differentiated:
/// the trilinear interpolant's own gradient is discontinuous across cell faces and only O(h)
/// accurate, the interpolated field is continuous and O(h^2), as phi is; the two differ by
/// O(h^2), which the flows' step control, deciding on values, absorbs.
class Soft_correspondence {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Point_map = CGAL::Pointer_property_map<Point>::type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Point_map, CGAL::Search_traits_3<Kernel>>;
  using Tree = CGAL::Kd_tree<Traits>;
  using Nearest = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Sphere = CGAL::Fuzzy_sphere<Traits>;

  using Grid = Trilinear_grid<5>;  // phi, grad phi, H (see the class comment)

  // A fixed point set with its kd-tree (for the nearest neighbourhoods).
  struct Indexed_points {
    std::vector<Point> points;
    std::unique_ptr<Tree> tree;
    void reset(const Vertex_matrix& V, bool build_tree) {
      points.resize(static_cast<std::size_t>(V.rows()));
      for (Eigen::Index i = 0; i < V.rows(); ++i) points[i] = Point(V(i, 0), V(i, 1), V(i, 2));
      tree.reset();
      if (!build_tree) return;
      std::vector<std::size_t> ids(points.size());
      for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
      tree = std::make_unique<Tree>(ids.begin(), ids.end(), Tree::Splitter(),
                                    Traits(CGAL::make_property_map(points)));
      tree->build();
    }
  };

  // Compressed lists of neighbours with the log of their weights.
  struct Neighbour_lists {
    std::vector<std::size_t> offsets;
    std::vector<int> index;
    std::vector<double> weight;
    template <class Fn> void for_each(std::size_t q, const Fn& fn) const {
      for (std::size_t k = offsets[q]; k < offsets[q + 1]; ++k) fn(index[k], weight[k]);
    }
  };

public:
  Soft_correspondence(const Discrete_geometry& target, const Discrete_geometry& template_reference,
                      const Distance_options& options, Distance_sides sides)
      : options_(options), sides_(sides) {
    if (options.precomputed_grid && sides != Distance_sides::template_to_target)
      throw Surface_mesh_flows::Invalid_input(
          "distance: the precomputed grid serves the template-to-target (one-sided) distances only");
    if (options.precomputed_grid && options.curvature_weight > 0)
      throw Surface_mesh_flows::Invalid_input(
          "distance: the precomputed grid cannot take the curvature-enhanced distance (it depends on the template's curvature)");
    if (!(options.grid_spacing > 0) || !std::isfinite(options.grid_spacing))
      throw Surface_mesh_flows::Invalid_input("distance: grid_spacing must be positive");
    if (!(options.grid_padding >= 0) || !std::isfinite(options.grid_padding))
      throw Surface_mesh_flows::Invalid_input("distance: grid_padding must be >= 0");
    if (!(options.alpha >= 1) || !std::isfinite(options.alpha))
      throw Surface_mesh_flows::Invalid_input("distance: alpha must be >= 1");
    if (!(options.epsilon > 0) || !std::isfinite(options.epsilon))
      throw Surface_mesh_flows::Invalid_input("distance: epsilon must be positive");
    if (!(options.padding > 0 && options.padding <= 1))
      throw Surface_mesh_flows::Invalid_input("distance: padding must be in (0, 1]");
    if (!(options.neighbourhood_margin >= 0) || !std::isfinite(options.neighbourhood_margin))
      throw Surface_mesh_flows::Invalid_input("distance: neighbourhood_margin must be >= 0");
    if (options.neighbourhood_limit < 0)
      throw Surface_mesh_flows::Invalid_input("distance: neighbourhood_limit must be >= 0 (0: no limit)");
    if (!(options.curvature_weight >= 0) || !(options.curvature_smoothing >= 0 && options.curvature_smoothing <= 1))
      throw Surface_mesh_flows::Invalid_input("distance: curvature weight >= 0, smoothing in [0, 1]");
    // Plain products stay within double range while eps^(4 alpha) does; beyond, logarithms.
    linear_ = options.alpha * -std::log10(options.epsilon) < 60;
    scale_ = target.bounding_box_diagonal();
    if (!(scale_ > 0)) throw Surface_mesh_flows::Invalid_input("distance: the target is a single point");
    Y_ = target.positions() / scale_;
    my_ = target.mass() / target.area();
    margin_ = options.neighbourhood_margin * std::sqrt(target.area() / double(target.number_of_vertices())) / scale_;
    if (uses_curvature()) KY_ = dimensionless_curvature(target, options.curvature_smoothing, scale_);
    target_points_.reset(Y_, options.neighbourhood == Neighbourhood::nearest);
    set_template_reference(template_reference);
    if (options.precomputed_grid) build_grid(target);
  }

  /// Freezes the template's masses (and curvatures) at those of `reference`: the energy is
  /// then an exact function of the positions, consistent with its differential.
  void set_template_reference(const Discrete_geometry& reference) {
    mx_ = reference.mass() / reference.area();
    if (uses_curvature()) KX_ = dimensionless_curvature(reference, options_.curvature_smoothing, scale_);
    evaluated_ = false;
  }

  double scale() const { return scale_; }
  double alpha() const { return options_.alpha; }
  double epsilon() const { return options_.epsilon; }  // in units of the scale
  bool uses_curvature() const { return options_.curvature_weight > 0; }
  bool has_template_sums() const { return sides_ != Distance_sides::target_to_template; }  // the f_i
  bool has_target_sums() const { return sides_ != Distance_sides::template_to_target; }    // the g_j
  /// The precomputed grid's nodes (0 without one).
  std::size_t grid_nodes() const { return grid_ ? grid_->number_of_nodes() : 0; }
  Eigen::Index template_size() const { return X_.rows(); }
  Eigen::Index target_size() const { return Y_.rows(); }
  const Vector& template_weights() const { return mx_; }  // M^X / A_X
  const Vector& target_weights() const { return my_; }    // M^Y / A_Y
  const Vector& log_f() const { return log_f_; }
  const Vector& log_g() const { return log_g_; }

  /// Builds the nearest neighbourhoods at `g` and keeps them for later evaluations, until the
  /// next call (see Soft_distance_energy::update()).
  void fix_neighbourhoods(const Discrete_geometry& g) {
    if (options_.neighbourhood != Neighbourhood::nearest || grid_) return;
    check_size(g);
    X_ = g.positions() / scale_;
    build_neighbourhoods();
    neighbourhoods_fixed_ = true;
    evaluated_ = false;
  }

  /// Computes log f, log g (those of the sides taken; the other is left empty) for the template
  /// positions, and the neighbourhoods (nearest form) unless they are fixed.
  void evaluate(const Discrete_geometry& g) {
    check_size(g);
    if (evaluated_ && (g.positions() / scale_ - X_).isZero(0))
      return;  // the integrators ask for the value and then the differential of one state
    evaluated_ = true;
    X_ = g.positions() / scale_;
    const double alpha = options_.alpha;
    if (grid_) {
      interpolate_template_sums();
      log_f_ = -2 * alpha * fields_.col(0).array().log();
      return;
    }
    if (options_.neighbourhood == Neighbourhood::nearest && !neighbourhoods_fixed_) build_neighbourhoods();
    log_f_.resize(has_template_sums() ? X_.rows() : 0);
    parallel_for(std::size_t(log_f_.size()), [&](std::size_t i) {
      log_f_(i) = soft_sum([&](auto&& add) {
        for_forward(int(i), [&](int j, double w) { add(d(int(i), j), w); });
      });
    });
    log_g_.resize(has_target_sums() ? Y_.rows() : 0);
    parallel_for(std::size_t(log_g_.size()), [&](std::size_t j) {
      log_g_(j) = soft_sum([&](auto&& add) {
        for_backward(int(j), [&](int i, double w) { add(d(i, int(j)), w); });
      });
    });
  }

  /// grad_i = sum_{j in N(i)} w_ij (x'_i - y'_j) + sum_{j : i in N(j)} w'_ji (x'_i - y'_j) with
  ///   w_ij  = exp(log_a_i + log nu_ij - (alpha+1) log d_ij) kappa_ij
  ///   w'_ji = exp(log_b_j + log mu_ji - (alpha+1) log d_ij) kappa_ij
  /// (x' = x / s; kappa the curvature factor); a one-sided distance leaves the sum it does not
  /// take (and its coefficients) out. When `weight_sums` is given, also W_i = sum of all weights
  /// of i and WY_i = sum weights * y'_j.
  void accumulate(const Vector& log_a, const Vector& log_b, Vertex_matrix& gradient,
                  Vector* weight_sums = nullptr, Vertex_matrix* weighted_targets = nullptr) const {
    const double alpha = options_.alpha;
    gradient.setZero(X_.rows(), 3);
    if (weight_sums) weight_sums->setZero(X_.rows());
    if (weighted_targets) weighted_targets->setZero(X_.rows(), 3);
    if (grid_) {  // c_i = a_i f_i: grad_i = c_i grad phi / phi, W_i = c_i H, WY_i = W_i x'_i - grad_i
      parallel_for(std::size_t(X_.rows()), [&](std::size_t ii) {
        const Eigen::Index i = Eigen::Index(ii);
        const double c = std::exp(log_a(i) + log_f_(i));
        gradient.row(i) = (c / fields_(i, 0)) * fields_.row(i).segment<3>(1);
        if (weight_sums) (*weight_sums)(i) = c * fields_(i, 4);
        if (weighted_targets) weighted_targets->row(i) = c * fields_(i, 4) * X_.row(i) - gradient.row(i);
      });
      return;
    }
    const bool with_forward = has_template_sums(), with_backward = has_target_sums();
    const Vector b = log_b.array().exp();
    parallel_for(std::size_t(X_.rows()), [&](std::size_t ii) {
      const int i = int(ii);
      const double a = with_forward ? std::exp(log_a(i)) : 0;
      Eigen::RowVector3d grad = Eigen::RowVector3d::Zero(), wy = Eigen::RowVector3d::Zero();
      double wsum = 0;
      // coefficient * pair weight * d^-(alpha+1) * kappa, in the linear or the log domain
      auto add = [&](int j, double coefficient, double log_coefficient, double w) {
        const double weight = (linear_ ? coefficient * w * power(d(i, j), -(alpha + 1))
                                       : std::exp(log_coefficient + std::log(w) - (alpha + 1) * std::log(d(i, j)))) *
                              kappa(i, j);
        grad += weight * (X_.row(i) - Y_.row(j));
        wsum += weight;
        wy += weight * Y_.row(j);
      };
      if (with_forward) for_forward(i, [&](int j, double w) { add(j, a, log_a(i), w); });
      if (with_backward)
        for_affecting(i, [&](int j, double w) { add(j, b(j), log_b(j), w); });
      gradient.row(i) = grad;
      if (weight_sums) (*weight_sums)(i) = wsum;
      if (weighted_targets) weighted_targets->row(i) = wy;
    });
  }

private:
  double kappa(int i, int j) const {
    if (!uses_curvature()) return 1;
    const double dk = KX_(i) - KY_(j);
    return 1 + options_.curvature_weight * dk * dk;
  }
  double d(int i, int j) const { return d(X_.row(i), j, kappa(i, j)); }
  template <class Row> double d(const Row& x, int j, double kappa = 1) const {
    return kappa * (x - Y_.row(j)).squaredNorm() + options_.epsilon * options_.epsilon;
  }
  // x^p, by multiplications for the usual integer exponents (no transcendental per pair)
  static double power(double x, double p) {
    const double n = std::abs(p);
    if (n == std::floor(n) && n <= 32) {
      double r = 1, base = p < 0 ? 1 / x : x;
      for (int e = int(n); e > 0; e >>= 1, base *= base)
        if (e & 1) r *= base;
      return r;
    }
    return std::pow(x, p);
  }
  // log sum_k w_k d_k^-alpha over the pairs (d_k, w_k) `visit` hands to its callback
  template <class Visit>
  double soft_sum(const Visit& visit) const {
    const double alpha = options_.alpha;
    if (linear_) {
      double sum = 0;
      visit([&](double d, double w) { sum += w * power(d, -alpha); });
      return std::log(sum);
    }
    Log_sum sum;
    visit([&](double d, double w) { sum.add(std::log(w) - alpha * std::log(d)); });
    return sum.value();
  }

  // Rows (phi, grad phi, H) at `points` (scaled), exactly (see the class comment), over all
  // pairs or over each point's padded nearest neighbourhood, searched afresh.
  Grid::Node_values template_sums_at(const Vertex_matrix& points) const {
    const std::size_t n = std::size_t(points.rows());
    Neighbour_lists lists;
    if (options_.neighbourhood == Neighbourhood::nearest) {
      std::vector<std::size_t> all(n);
      for (std::size_t q = 0; q < n; ++q) all[q] = q;
      std::vector<std::vector<int>> candidates(n);
      gather_candidates(points, target_points_, all, candidates);
      filter_neighbourhoods(points, Y_, my_, options_.padding, candidates, lists);
    }
    Grid::Node_values rows(points.rows(), 5);
    const double alpha = options_.alpha;
    parallel_for(n, [&](std::size_t q) {
      const Eigen::RowVector3d p = points.row(Eigen::Index(q));
      auto for_neighbours = [&](const auto& fn) {
        if (options_.neighbourhood == Neighbourhood::all_pairs)
          for (int j = 0; j < int(Y_.rows()); ++j) fn(j, my_(j));
        else
          lists.for_each(q, fn);
      };
      const double log_f = soft_sum([&](auto&& add) { for_neighbours([&](int j, double w) { add(d(p, j), w); }); });
      const double inverse_f = std::exp(-log_f);
      Eigen::RowVector3d grad = Eigen::RowVector3d::Zero();
      double H = 0;
      for_neighbours([&](int j, double w) {
        const double weight = linear_ ? w * power(d(p, j), -(alpha + 1)) * inverse_f
                                      : std::exp(std::log(w) - (alpha + 1) * std::log(d(p, j)) - log_f);
        grad += weight * (p - Y_.row(j));
        H += weight;
      });
      const double phi = std::exp(-log_f / (2 * alpha));
      rows.row(Eigen::Index(q)) << phi, phi * grad, H;
    });
    return rows;
  }

  // The grid of spacing `grid_spacing` mean target edge lengths over Y's bounding box padded by
  // `grid_padding` diagonals, its nodes evaluated exactly in batches (which bound the memory of
  // the nearest form's neighbour lists).
  void build_grid(const Discrete_geometry& target) {
    const Surface_mesh_flows::Face_matrix& F = target.faces();
    double edges = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int c = 0; c < 3; ++c) edges += (Y_.row(F(f, c)) - Y_.row(F(f, (c + 1) % 3))).norm();
    const double h = options_.grid_spacing * edges / double(3 * F.rows());
    const double pad = options_.grid_padding;
    Grid grid((Y_.colwise().minCoeff().array() - pad).matrix(), (Y_.colwise().maxCoeff().array() + pad).matrix(), h);
    if (grid.number_of_nodes() > options_.grid_max_nodes)
      throw Surface_mesh_flows::Invalid_input(
          "distance: the precomputed grid would have " + std::to_string(grid.number_of_nodes()) +
          " nodes, more than grid_max_nodes (" + std::to_string(options_.grid_max_nodes) + "): raise grid_spacing");
    Grid::Node_values values(Eigen::Index(grid.number_of_nodes()), 5);
    const std::size_t batch = std::size_t(1) << 16;
    for (std::size_t first = 0; first < grid.number_of_nodes(); first += batch) {
      const std::size_t count = std::min(batch, grid.number_of_nodes() - first);
      Vertex_matrix nodes(Eigen::Index(count), 3);
      for (std::size_t k = 0; k < count; ++k) nodes.row(Eigen::Index(k)) = grid.node(first + k);
      values.middleRows(Eigen::Index(first), Eigen::Index(count)) = template_sums_at(nodes);
    }
    grid.set_values(std::move(values));
    grid_ = std::move(grid);
  }

  // fields_ at X_: interpolated inside the grid, exact outside.
  void interpolate_template_sums() {
    fields_.resize(X_.rows(), 5);
    std::vector<char> inside(std::size_t(X_.rows()));
    parallel_for(std::size_t(X_.rows()), [&](std::size_t i) {
      const Eigen::RowVector3d x = X_.row(Eigen::Index(i));
      inside[i] = grid_->contains(x);
      if (inside[i]) fields_.row(Eigen::Index(i)) = grid_->interpolate(x);
    });
    std::vector<Eigen::Index> outside;
    for (std::size_t i = 0; i < inside.size(); ++i)
      if (!inside[i]) outside.push_back(Eigen::Index(i));
    if (outside.empty()) return;
    Vertex_matrix points(Eigen::Index(outside.size()), 3);
    for (std::size_t k = 0; k < outside.size(); ++k) points.row(Eigen::Index(k)) = X_.row(outside[k]);
    const Grid::Node_values exact = template_sums_at(points);
    for (std::size_t k = 0; k < outside.size(); ++k) fields_.row(outside[k]) = exact.row(Eigen::Index(k));
  }

  template <class Fn> void for_forward(int i, const Fn& fn) const {
    if (options_.neighbourhood == Neighbourhood::all_pairs) {
      for (int j = 0; j < int(Y_.rows()); ++j) fn(j, my_(j));
      return;
    }
    forward_.for_each(std::size_t(i), fn);
  }
  template <class Fn> void for_backward(int j, const Fn& fn) const {
    if (options_.neighbourhood == Neighbourhood::all_pairs) {
      for (int i = 0; i < int(X_.rows()); ++i) fn(i, mx_(i));
      return;
    }
    backward_.for_each(std::size_t(j), fn);
  }
  // The j whose neighbourhood N(j) contains i, with log mu_ji.
  template <class Fn> void for_affecting(int i, const Fn& fn) const {
    if (options_.neighbourhood == Neighbourhood::all_pairs) {
      for (int j = 0; j < int(Y_.rows()); ++j) fn(j, mx_(i));
      return;
    }
    affecting_.for_each(std::size_t(i), fn);
  }

  void check_size(const Discrete_geometry& g) const {
    if (g.number_of_vertices() != mx_.size())
      throw Surface_mesh_flows::Invalid_input("distance: the template's vertex count changed");
  }

  // Candidates of radius (1 + delta) d_b + (2 + delta) m around each query, d_b its nearest
  // distance then: after the query or the points moved by at most the margin m, its padded
  // neighbourhood N(q) = { p : |q - p| <= (1 + delta) min |q - p'| } lies among them (the
  // nearest point is at most d_b + m away, a member at most (1 + delta)(d_b + m), and was at
  // most m nearer to the old position). Sorted, so the lists filtered from them are the ones a
  // fresh search gives, in one order. With a neighbourhood limit L, the L nearest within that
  // radius: a k-nearest search, whose cost does not grow with the distance.
  void gather_candidates(const Vertex_matrix& queries, const Indexed_points& points,
                         const std::vector<std::size_t>& which,
                         std::vector<std::vector<int>>& candidates) const {
    const double slack = (2 + options_.padding) * margin_;
    const int limit = options_.neighbourhood_limit;
    parallel_for(which.size(), [&](std::size_t k) {
      const std::size_t q = which[k];
      const Point query(queries(q, 0), queries(q, 1), queries(q, 2));
      Nearest nearest(*points.tree, query, limit > 0 ? unsigned(limit) : 1u, 0, true,
                      points.tree->traits().point_property_map());
      const double radius = (1 + options_.padding) * std::sqrt(nearest.begin()->second) + slack + 1e-12;
      std::vector<std::size_t> ids;
      if (limit > 0) {
        for (const auto& [id, squared_distance] : nearest)
          if (std::sqrt(squared_distance) <= radius) ids.push_back(id);
      } else {
        points.tree->search(std::back_inserter(ids), Sphere(query, radius, 0, points.tree->traits()));
      }
      candidates[q].assign(ids.begin(), ids.end());
      if (candidates[q].empty()) candidates[q].push_back(int(nearest.begin()->first));
      std::sort(candidates[q].begin(), candidates[q].end());
    });
  }

  // N(q) among the candidates of q, with the weights mass / mass sum of N(q).
  static void filter_neighbourhoods(const Vertex_matrix& queries, const Vertex_matrix& points,
                                    const Vector& masses, double padding,
                                    const std::vector<std::vector<int>>& candidates, Neighbour_lists& lists) {
    const std::size_t n = static_cast<std::size_t>(queries.rows());
    std::vector<double> radius2(n), area(n);
    lists.offsets.assign(n + 1, 0);
    auto squared_distance = [&](std::size_t q, int p) { return (queries.row(q) - points.row(p)).squaredNorm(); };
    parallel_for(n, [&](std::size_t q) {
      double d2_min = std::numeric_limits<double>::infinity();
      for (int p : candidates[q]) d2_min = std::min(d2_min, squared_distance(q, p));
      const double radius = (1 + padding) * std::sqrt(d2_min) + 1e-12;
      radius2[q] = radius * radius;
      std::size_t count = 0;
      for (int p : candidates[q])
        if (squared_distance(q, p) <= radius2[q]) {
          ++count;
          area[q] += masses(p);
        }
      lists.offsets[q + 1] = count;
    });
    for (std::size_t q = 0; q < n; ++q) lists.offsets[q + 1] += lists.offsets[q];
    lists.index.resize(lists.offsets[n]);
    lists.weight.resize(lists.offsets[n]);
    parallel_for(n, [&](std::size_t q) {
      std::size_t k = lists.offsets[q];
      for (int p : candidates[q])
        if (squared_distance(q, p) <= radius2[q]) {
          lists.index[k] = p;
          lists.weight[k++] = masses(p) / area[q];
        }
    });
  }

  // The neighbourhoods at X_ of the sides taken: candidates are searched again only where the
  // margin is used up (per template vertex forward; for all target vertices backward once any
  // template vertex has moved farther), then filtered; the kd-tree searches are most of the cost
  // of a step.
  void build_neighbourhoods() {
    if (has_template_sums()) build_forward_neighbourhoods();
    if (has_target_sums()) build_backward_neighbourhoods();
  }
  void build_forward_neighbourhoods() {
    const std::size_t P = std::size_t(X_.rows());
    const bool first = forward_candidates_.size() != P;
    if (first) {
      forward_candidates_.assign(P, {});
      forward_gathered_at_ = X_;
    }
    std::vector<std::size_t> stale;
    for (std::size_t i = 0; i < P; ++i)
      if (first || (X_.row(i) - forward_gathered_at_.row(i)).norm() > margin_) {
        stale.push_back(i);
        forward_gathered_at_.row(i) = X_.row(i);
      }
    gather_candidates(X_, target_points_, stale, forward_candidates_);
    filter_neighbourhoods(X_, Y_, my_, options_.padding, forward_candidates_, forward_);
  }
  void build_backward_neighbourhoods() {
    const std::size_t P = std::size_t(X_.rows()), Q = std::size_t(Y_.rows());
    if (backward_candidates_.size() != Q || (X_ - backward_gathered_at_).rowwise().norm().maxCoeff() > margin_) {
      Indexed_points template_points;
      template_points.reset(X_, true);
      std::vector<std::size_t> all(Q);
      for (std::size_t j = 0; j < Q; ++j) all[j] = j;
      backward_candidates_.assign(Q, {});
      gather_candidates(Y_, template_points, all, backward_candidates_);
      backward_gathered_at_ = X_;
    }
    filter_neighbourhoods(Y_, X_, mx_, options_.padding, backward_candidates_, backward_);
    // transpose backward (j -> i) into affecting (i -> j)
    affecting_.offsets.assign(P + 1, 0);
    for (int i : backward_.index) ++affecting_.offsets[std::size_t(i) + 1];
    for (std::size_t i = 0; i < P; ++i) affecting_.offsets[i + 1] += affecting_.offsets[i];
    affecting_.index.resize(backward_.index.size());
    affecting_.weight.resize(backward_.index.size());
    std::vector<std::size_t> cursor(affecting_.offsets.begin(), affecting_.offsets.end() - 1);
    for (std::size_t j = 0; j < Q; ++j)
      for (std::size_t k = backward_.offsets[j]; k < backward_.offsets[j + 1]; ++k) {
        const std::size_t slot = cursor[std::size_t(backward_.index[k])]++;
        affecting_.index[slot] = int(j);
        affecting_.weight[slot] = backward_.weight[k];
      }
  }

  Distance_options options_;
  Distance_sides sides_;
  bool evaluated_ = false;
  bool neighbourhoods_fixed_ = false;
  bool linear_ = true;
  double scale_ = 1;
  double margin_ = 0;  // of the candidates, in units of the scale
  Vertex_matrix Y_, X_;
  Vertex_matrix forward_gathered_at_, backward_gathered_at_;  // template positions at the searches
  Vector my_, mx_, KY_, KX_;
  Vector log_f_, log_g_;
  Indexed_points target_points_;
  std::optional<Grid> grid_;
  Grid::Node_values fields_;  // (phi, grad phi, H) at X_, with the grid
  std::vector<std::vector<int>> forward_candidates_, backward_candidates_;
  Neighbour_lists forward_, backward_, affecting_;
};

}  // namespace internal
}  // namespace Surface_mesh_matching
}  // namespace CGAL

#endif
