// SPDX-License-Identifier: LGPL-3.0-or-later
#ifndef CGAL_SURFACE_MESH_FLOWS_PART_SEGMENTATION_H
#define CGAL_SURFACE_MESH_FLOWS_PART_SEGMENTATION_H

#include <CGAL/Surface_mesh_flows/Discrete_geometry.h>

#include <Eigen/Geometry>  // Discrete_geometry::volume() uses cross() without including it

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Surface_mesh_flows {

/// Settings of `Part_segmentation`.
struct Part_segmentation_options {
  /// Half-width h of the blending band around each part boundary, as a fraction of the
  /// bounding-box diagonal of the rest shape. 0 gives hard (0/1) part weights.
  double band_width = 0.03;
};

/// A segmentation of a triangle mesh into parts S_0..S_{K-1} arranged in a tree, with joints and
/// blended part weights (SPEC 2.2, text 3.4.3.2). Built once from the rest shape; the weights
/// stay attached to the vertices (Lagrangian), the joints move with the positions.
///
/// - Labels: one integer per vertex (any values); the distinct labels, in increasing order, are
///   the parts 0..K-1 (`label_of_part()` maps back). Every part must be connected through its
///   own edges.
/// - Tree: given as (child label, parent label) pairs (a tree covering all parts, each child
///   sharing an edge with its parent), or inferred: root = the part with the most vertices (ties:
///   smallest label), then breadth-first over the part adjacency graph (neighbours in label
///   order).
/// - Joint c_k of a non-root part: centroid of the midpoints of the edges between part k and
///   its parent, recomputed from any positions by `joint()`.
/// - Part weights phi_k(i) >= 0, sum_k phi_k(i) = 1. With h = band_width * diagonal and
///   d_k(i) the graph (edge-path) distance from vertex i to the boundary of part k (measured to
///   the midpoints of the edges leaving part k; 0 inside part k):
///     phi_k(i) = K(d_k(i)/h) / sum_j K(d_j(i)/h),   K(t) = 1 - 3t^2 + 2t^3 on [0,1], 0 beyond.
///   A vertex farther than h from every other part belongs to its own part only; across a
///   boundary the weights go smoothly from 1 to 1/2 (at the boundary) to 0 over the band.
///   Graph distance is used rather than a distance to a joint plane because part boundaries
///   need not be planar and the band then follows the surface.
/// - Subtree weights s_k(i) = sum of phi_j(i) over the parts j in the subtree of k
///   (s_root = 1): the weight with which vertex i follows a rotation about joint c_k.
/// Part weights of a probabilistic segmentation can replace the blended ones (`set_weights()`).
/// Cost: O(P + E log E) for the connectivity checks and the bounded Dijkstra searches.
/// Throws `Invalid_input` naming the problem: wrong label count, disconnected part, empty or
/// unknown part in a given tree, a tree with a cycle, several roots or a repeated child, a
/// child that shares no edge with its parent, parts not all reachable from the root.
/// A label on several components (both legs given one label) is what `split_disconnected_parts()`
/// turns into one part per component.
class Part_segmentation {
public:
  using Tree = std::vector<std::pair<int, int>>;  ///< (child label, parent label) pairs

  /// Tree inferred from part adjacency.
  Part_segmentation(const Discrete_geometry& g, const std::vector<int>& labels,
                    Part_segmentation_options options = {}) {
    build_parts(g, labels);
    infer_tree();
    finish(g, options);
  }
  /// Tree given as (child label, parent label) pairs.
  Part_segmentation(const Discrete_geometry& g, const std::vector<int>& labels, const Tree& tree,
                    Part_segmentation_options options = {}) {
    build_parts(g, labels);
    set_tree(tree);
    finish(g, options);
  }

  int number_of_parts() const { return static_cast<int>(part_labels_.size()); }
  int number_of_vertices() const { return static_cast<int>(part_of_vertex_.size()); }
  /// Part index (0..K-1) of each vertex.
  const std::vector<int>& part_of_vertex() const { return part_of_vertex_; }
  /// The input label of a part.
  int label_of_part(int k) const { return part_labels_[static_cast<std::size_t>(k)]; }
  int root() const { return root_; }
  /// Parent part, -1 for the root.
  int parent(int k) const { return parent_[static_cast<std::size_t>(k)]; }
  /// Depth in the tree: 0 for the root, 1 for its children, ...
  int depth(int k) const { return depth_[static_cast<std::size_t>(k)]; }
  /// All parts, root first, in breadth-first order (parents before children).
  const std::vector<int>& breadth_first_order() const { return order_; }
  /// The tree as (child label, parent label) pairs, in breadth-first order: with the labels of
  /// another mesh of the same shape (a multiresolution level) it rebuilds the same tree there.
  Tree tree() const {
    Tree t;
    for (int k : order_)
      if (k != root_) t.emplace_back(label_of_part(k), label_of_part(parent(k)));
    return t;
  }
  /// The label of each vertex (the labels it was built from).
  std::vector<int> vertex_labels() const {
    std::vector<int> labels(part_of_vertex_.size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = label_of_part(part_of_vertex_[i]);
    return labels;
  }
  const Part_segmentation_options& options() const { return options_; }
  /// The edges (vertex pairs) between a non-root part and its parent.
  const std::vector<std::pair<int, int>>& joint_edges(int k) const {
    return joint_edges_[static_cast<std::size_t>(k)];
  }
  /// Joint c_k of a non-root part at positions X: centroid of its joint edges' midpoints.
  Eigen::RowVector3d joint(int k, const Vertex_matrix& X) const {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (const auto& [i, j] : joint_edges(k)) c += 0.5 * (X.row(i) + X.row(j));
    return c / static_cast<double>(joint_edges(k).size());
  }
  /// P x K part weights phi (partition of unity); column k = part k.
  const Sparse_matrix& weights() const { return weights_; }
  /// Replaces the blended weights by given ones (a probabilistic segmentation): P x K,
  /// non-negative, each row summing to 1. The labels still define the parts, tree and joints.
  void set_weights(const Sparse_matrix& phi) {
    if (phi.rows() != number_of_vertices() || phi.cols() != number_of_parts())
      throw Invalid_input("part weights: expected " + std::to_string(number_of_vertices()) + " x " +
                          std::to_string(number_of_parts()) + ", got " + std::to_string(phi.rows()) +
                          " x " + std::to_string(phi.cols()));
    Vector row_sums = Vector::Zero(phi.rows());
    for (int k = 0; k < phi.outerSize(); ++k)
      for (Sparse_matrix::InnerIterator it(phi, k); it; ++it) {
        if (!(it.value() >= 0) || !std::isfinite(it.value()))
          throw Invalid_input("part weights: vertex " + std::to_string(it.row()) +
                              " has a negative or non-finite weight");
        row_sums(it.row()) += it.value();
      }
    for (Eigen::Index i = 0; i < row_sums.size(); ++i)
      if (!(std::abs(row_sums(i) - 1) <= 1e-9))
        throw Invalid_input("part weights: the weights of vertex " + std::to_string(i) +
                            " sum to " + std::to_string(row_sums(i)) + ", not 1");
    weights_ = phi;
    sum_subtree_weights();
  }
  /// P x K subtree weights s; column k = sum of the weight columns of k's subtree.
  const Sparse_matrix& subtree_weights() const { return subtree_weights_; }

private:
  void build_parts(const Discrete_geometry& g, const std::vector<int>& labels) {
    const auto P = static_cast<std::size_t>(g.number_of_vertices());
    if (labels.size() != P)
      throw Invalid_input("segmentation has " + std::to_string(labels.size()) +
                          " labels but the mesh has " + std::to_string(P) + " vertices");
    part_labels_ = labels;
    std::sort(part_labels_.begin(), part_labels_.end());
    part_labels_.erase(std::unique(part_labels_.begin(), part_labels_.end()), part_labels_.end());
    part_of_vertex_.resize(P);
    for (std::size_t i = 0; i < P; ++i) part_of_vertex_[i] = part_index(labels[i]);
    sizes_.assign(part_labels_.size(), 0);
    for (int k : part_of_vertex_) ++sizes_[static_cast<std::size_t>(k)];
    // Each part connected through its own edges: one breadth-first search per part.
    const auto& rings = g.one_rings();
    std::vector<bool> seen(P, false);
    std::vector<bool> part_seen(part_labels_.size(), false);
    for (std::size_t s = 0; s < P; ++s) {
      if (seen[s]) continue;
      const int k = part_of_vertex_[s];
      if (part_seen[static_cast<std::size_t>(k)])
        throw Invalid_input("part with label " + std::to_string(part_labels_[k]) +
                            " is not connected (vertices " + std::to_string(first_vertex(k)) +
                            " and " + std::to_string(s) + " are in different components)");
      part_seen[static_cast<std::size_t>(k)] = true;
      std::vector<std::size_t> stack{s};
      seen[s] = true;
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (int j : rings[i])
          if (!seen[j] && part_of_vertex_[j] == k) seen[j] = true, stack.push_back(j);
      }
    }
    rings_ = &rings;
    edges_ = &g.edges();
  }

  int part_index(int label) const {
    auto it = std::lower_bound(part_labels_.begin(), part_labels_.end(), label);
    if (it == part_labels_.end() || *it != label) return -1;
    return static_cast<int>(it - part_labels_.begin());
  }
  std::size_t first_vertex(int k) const {
    return static_cast<std::size_t>(
        std::find(part_of_vertex_.begin(), part_of_vertex_.end(), k) - part_of_vertex_.begin());
  }
  std::string label_name(int k) const { return std::to_string(part_labels_[static_cast<std::size_t>(k)]); }

  // Edges between each pair of adjacent parts (a < b).
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> part_adjacency() const {
    std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> adjacency;
    for (const auto& [i, j] : *edges_) {
      const int a = part_of_vertex_[i], b = part_of_vertex_[j];
      if (a != b) adjacency[std::minmax(a, b)].emplace_back(i, j);
    }
    return adjacency;
  }

  void infer_tree() {
    const int K = number_of_parts();
    root_ = static_cast<int>(std::max_element(sizes_.begin(), sizes_.end()) - sizes_.begin());
    std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(K));
    for (const auto& entry : part_adjacency()) {
      neighbours[entry.first.first].push_back(entry.first.second);
      neighbours[entry.first.second].push_back(entry.first.first);
    }
    parent_.assign(static_cast<std::size_t>(K), -2);
    parent_[root_] = -1;
    std::queue<int> queue;
    queue.push(root_);
    while (!queue.empty()) {
      const int k = queue.front();
      queue.pop();
      std::sort(neighbours[k].begin(), neighbours[k].end());
      for (int j : neighbours[k])
        if (parent_[j] == -2) parent_[j] = k, queue.push(j);
    }
    for (int k = 0; k < K; ++k)
      if (parent_[k] == -2)
        throw Invalid_input("part with label " + label_name(k) +
                            " is not connected to the root part (label " + label_name(root_) +
                            ") through adjacent parts (a mesh of several components is not "
                            "supported)");
  }

  void set_tree(const Tree& tree) {
    const int K = number_of_parts();
    parent_.assign(static_cast<std::size_t>(K), -1);
    for (const auto& [child_label, parent_label] : tree) {
      const int child = part_index(child_label), parent = part_index(parent_label);
      for (auto [label, index] : {std::pair{child_label, child}, std::pair{parent_label, parent}})
        if (index < 0)
          throw Invalid_input("part tree: part with label " + std::to_string(label) +
                              " is empty (no vertex has this label)");
      if (child == parent)
        throw Invalid_input("part tree: part with label " + std::to_string(child_label) +
                            " is its own parent");
      if (parent_[child] != -1)
        throw Invalid_input("part tree: part with label " + std::to_string(child_label) +
                            " has two parents");
      parent_[child] = parent;
    }
    root_ = -1;
    for (int k = 0; k < K; ++k) {
      if (parent_[k] != -1) continue;
      if (root_ >= 0)
        throw Invalid_input("part tree has several roots (labels " + label_name(root_) + " and " +
                            label_name(k) + "): it must connect every part");
      root_ = k;
    }
    for (int k = 0; k < K; ++k) {  // walking up from k must reach the root within K steps
      int a = k;
      for (int steps = 0; a != -1; ++steps, a = parent_[a])
        if (steps > K)
          throw Invalid_input("part tree has a cycle through the part with label " + label_name(k));
    }
  }

  void finish(const Discrete_geometry& g, const Part_segmentation_options& options) {
    options_ = options;
    const int K = number_of_parts();
    // Breadth-first order and depths from the parent array.
    std::vector<std::vector<int>> children(static_cast<std::size_t>(K));
    for (int k = 0; k < K; ++k)
      if (parent_[k] >= 0) children[parent_[k]].push_back(k);
    order_ = {root_};
    depth_.assign(static_cast<std::size_t>(K), 0);
    for (std::size_t n = 0; n < order_.size(); ++n)
      for (int c : children[order_[n]]) depth_[c] = depth_[order_[n]] + 1, order_.push_back(c);
    // Joint edges.
    const auto adjacency = part_adjacency();
    joint_edges_.assign(static_cast<std::size_t>(K), {});
    for (int k = 0; k < K; ++k) {
      if (k == root_) continue;
      auto it = adjacency.find(std::minmax(k, parent_[k]));
      if (it == adjacency.end())
        throw Invalid_input("part tree: part with label " + label_name(k) +
                            " shares no edge with its parent (label " + label_name(parent_[k]) +
                            "), so it has no joint");
      joint_edges_[k] = it->second;
    }
    if (!(options.band_width >= 0))
      throw Invalid_input("part segmentation: band_width must be >= 0");
    blend(g.positions(), options.band_width * g.bounding_box_diagonal());
    rings_ = nullptr;
    edges_ = nullptr;
  }

  // Part weights from bounded Dijkstra searches out of each part (see the class comment).
  void blend(const Vertex_matrix& X, double h) {
    const int K = number_of_parts();
    const auto P = static_cast<std::size_t>(number_of_vertices());
    std::vector<std::vector<std::pair<int, double>>> kernel(P);  // (part, K(d/h)) per vertex
    for (std::size_t i = 0; i < P; ++i) kernel[i].emplace_back(part_of_vertex_[i], 1.0);
    if (h > 0) {
      std::vector<double> distance(P, std::numeric_limits<double>::infinity());
      std::vector<std::size_t> touched;
      using Entry = std::pair<double, int>;
      for (int k = 0; k < K; ++k) {
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
        auto relax = [&](int i, double d) {
          if (d >= distance[i] || d >= h) return;
          if (std::isinf(distance[i])) touched.push_back(static_cast<std::size_t>(i));
          distance[i] = d;
          heap.emplace(d, i);
        };
        for (const auto& [i, j] : *edges_) {  // sources: ends outside k of edges leaving k
          const bool in_i = part_of_vertex_[i] == k, in_j = part_of_vertex_[j] == k;
          if (in_i != in_j) relax(in_i ? j : i, 0.5 * (X.row(i) - X.row(j)).norm());
        }
        while (!heap.empty()) {
          const auto [d, i] = heap.top();
          heap.pop();
          if (d > distance[i]) continue;
          for (int j : (*rings_)[i])
            if (part_of_vertex_[j] != k) relax(j, d + (X.row(i) - X.row(j)).norm());
        }
        for (std::size_t i : touched) {
          const double t = distance[i] / h;
          kernel[i].emplace_back(k, 1 - t * t * (3 - 2 * t));
          distance[i] = std::numeric_limits<double>::infinity();
        }
        touched.clear();
      }
    }
    std::vector<Eigen::Triplet<double>> phi;
    for (std::size_t i = 0; i < P; ++i) {
      double total = 0;
      for (const auto& entry : kernel[i]) total += entry.second;
      for (const auto& [k, w] : kernel[i]) phi.emplace_back(static_cast<int>(i), k, w / total);
    }
    weights_.resize(static_cast<Eigen::Index>(P), K);
    weights_.setFromTriplets(phi.begin(), phi.end());
    sum_subtree_weights();
  }

  // s_k = sum of the weight columns of k's subtree; s_root = 1 exactly.
  void sum_subtree_weights() {
    std::vector<Eigen::Triplet<double>> s;
    for (int k = 0; k < weights_.outerSize(); ++k)
      for (Sparse_matrix::InnerIterator it(weights_, k); it; ++it)
        for (int a = k; a != root_; a = parent_[a]) s.emplace_back(it.row(), a, it.value());
    for (Eigen::Index i = 0; i < weights_.rows(); ++i) s.emplace_back(static_cast<int>(i), root_, 1.0);
    subtree_weights_.resize(weights_.rows(), weights_.cols());
    subtree_weights_.setFromTriplets(s.begin(), s.end());
  }

  std::vector<int> part_labels_, part_of_vertex_, sizes_, parent_, depth_, order_;
  int root_ = 0;
  Part_segmentation_options options_;
  std::vector<std::vector<std::pair<int, int>>> joint_edges_;
  Sparse_matrix weights_, subtree_weights_;
  // Connectivity of the geometry under construction (valid only inside the constructors).
  const std::vector<std::vector<int>>* rings_ = nullptr;
  const std::vector<std::pair<int, int>>* edges_ = nullptr;
};

/// A label whose vertices form several edge-connected components, as split by
/// `split_disconnected_parts()`.
struct Split_part {
  int label;                    ///< the input label, kept by its largest component
  std::vector<int> new_labels;  ///< the labels given to its other components, largest first
  std::vector<int> sizes;       ///< vertex counts of all its components, largest (kept) first
};

/// Labels in which every part is connected through its own edges: each component of a label
/// other than its largest gets a new label, counting up from the largest input label (ties in
/// size: the component with the smaller first vertex keeps the label). To a user a label means
/// "these vertices move alike", so two legs given one label become two parts, each with its own
/// joint. `splits` (optional) receives what was split, in increasing label order.
/// Cost O(P + E): one flood fill over the edges.
/// \throws Invalid_input when the label count differs from the vertex count
inline std::vector<int> split_disconnected_parts(const Discrete_geometry& g, const std::vector<int>& labels,
                                                 std::vector<Split_part>* splits = nullptr) {
  const auto P = static_cast<std::size_t>(g.number_of_vertices());
  if (labels.size() != P)
    throw Invalid_input("segmentation has " + std::to_string(labels.size()) + " labels but the mesh has " +
                        std::to_string(P) + " vertices");
  // Components of equal label, in order of their first vertex.
  std::vector<int> component(P, -1);
  std::vector<int> component_label, component_size;
  const auto& rings = g.one_rings();
  for (std::size_t s = 0; s < P; ++s) {
    if (component[s] >= 0) continue;
    const int c = static_cast<int>(component_label.size());
    component_label.push_back(labels[s]);
    component_size.push_back(0);
    std::vector<std::size_t> stack{s};
    component[s] = c;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++component_size[static_cast<std::size_t>(c)];
      for (int j : rings[i])
        if (component[j] < 0 && labels[j] == labels[i]) component[j] = c, stack.push_back(static_cast<std::size_t>(j));
    }
  }
  std::map<int, std::vector<int>> components_of_label;
  for (int c = 0; c < static_cast<int>(component_label.size()); ++c)
    components_of_label[component_label[static_cast<std::size_t>(c)]].push_back(c);
  int next_label = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end());
  std::vector<int> new_label_of_component(component_label);
  for (auto& [label, cs] : components_of_label) {
    if (cs.size() < 2) continue;
    std::stable_sort(cs.begin(), cs.end(), [&](int a, int b) {
      return component_size[static_cast<std::size_t>(a)] > component_size[static_cast<std::size_t>(b)];
    });
    Split_part split{label, {}, {}};
    for (std::size_t n = 0; n < cs.size(); ++n) {
      split.sizes.push_back(component_size[static_cast<std::size_t>(cs[n])]);
      if (n == 0) continue;
      new_label_of_component[static_cast<std::size_t>(cs[n])] = ++next_label;
      split.new_labels.push_back(next_label);
    }
    if (splits) splits->push_back(std::move(split));
  }
  std::vector<int> result(P);
  for (std::size_t i = 0; i < P; ++i) result[i] = new_label_of_component[static_cast<std::size_t>(component[i])];
  return result;
}

}  // namespace Surface_mesh_flows
}  // namespace CGAL

#endif
