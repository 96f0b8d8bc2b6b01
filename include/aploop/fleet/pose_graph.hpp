#pragma once
// Pose-graph refinement of the robots' frames (issue 13): the unknowns are
// one Sim(3) per robot session, T_common_session; the first robot's first
// session is fixed (it defines the common frame). Each verified inter-robot
// match contributes its inlier point pairs: the residual of a pair between
// sessions a and b is (T_common_a^-1 T_common_b b - a) / sigma, in a's
// frame, so no scale can shrink it away. A Cauchy loss bounds what one bad
// pair can pull. Solved with Ceres (Levenberg-Marquardt, quaternion
// manifold, log-scale parameter).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/fleet/sim3.hpp"
#include "aploop/fleet/sim3_ransac.hpp"

namespace aploop::fleet {

struct PoseGraphOptions {
  double loss_scale = 3.0;      ///< Cauchy scale in sigmas.
  int max_iterations = 50;      ///< Levenberg-Marquardt iterations.
  int max_pairs_per_edge = 40;  ///< Inlier pairs kept per constraint (evenly subsampled).
  [[nodiscard]] std::string validate(std::string_view owner = "graph") const;
};

struct PoseGraphEdge {
  std::size_t a = 0, b = 0;  ///< Node indices.
  std::vector<PointPair> pairs;
  double scale_ab = 1.0;  ///< The verified estimate's scale (weights sigma_b).
};

struct PoseGraphSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  std::size_t residuals = 0;
};

class PoseGraph {
 public:
  /// Returns the node index.
  std::size_t add_node(const Sim3& T_common_node, bool fixed);
  void add_edge(PoseGraphEdge edge, const PoseGraphOptions& options);
  /// Replaces edge `i` (the merger's bound on constraints per pair).
  void set_edge(std::size_t i, PoseGraphEdge edge, const PoseGraphOptions& options);
  [[nodiscard]] std::size_t nodes() const { return nodes_.size(); }
  [[nodiscard]] std::size_t edges() const { return edges_.size(); }
  [[nodiscard]] const Sim3& node(std::size_t i) const { return nodes_[i].T; }
  void set_node(std::size_t i, const Sim3& T) { nodes_[i].T = T; }
  /// Refines every node that is not fixed.
  PoseGraphSummary optimise(const PoseGraphOptions& options);

 private:
  struct Node {
    Sim3 T;
    bool fixed = false;
  };
  std::vector<Node> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace aploop::fleet
