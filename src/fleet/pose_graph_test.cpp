#include "aploop/fleet/pose_graph.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <random>

namespace aploop::fleet {
namespace {

Sim3 make(double angle, Eigen::Vector3d axis, Eigen::Vector3d t, double s) {
  Sim3 T;
  T.R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.t = t;
  T.scale = s;
  return T;
}

// Pairs between nodes a and b given their true common-frame transforms.
PoseGraphEdge edge(std::size_t a, std::size_t b, const Sim3& Ta, const Sim3& Tb, int n,
                   double sigma, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3, 3);
  std::normal_distribution<double> g(0, sigma);
  PoseGraphEdge e;
  e.a = a;
  e.b = b;
  const Sim3 T_a_b = Ta.inverse() * Tb;
  e.scale_ab = T_a_b.scale;
  for (int i = 0; i < n; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double cz = u(rng), cy = u(rng), cx = u(rng);
    const Eigen::Vector3d common(cx, cy, cz);
    PointPair p;
    const double nz = g(rng), ny = g(rng), nx = g(rng);
    p.a = Ta.inverse() * common + Eigen::Vector3d(nx, ny, nz);
    p.b = Tb.inverse() * common;
    p.sigma_a = sigma;
    p.sigma_b = sigma / T_a_b.scale;
    e.pairs.push_back(p);
  }
  return e;
}

TEST(PoseGraph, ThreeSessionsConvergeFromPerturbedStartsWithTheReferenceFixed) {
  std::mt19937 rng(3);
  const Sim3 T0;
  const Sim3 T1 = make(0.7, {0, 0, 1}, {1, 2, 0}, 0.8);
  const Sim3 T2 = make(-1.2, {0.1, 0, 1}, {-2, 1, 0.3}, 1.3);
  PoseGraph g;
  g.add_node(T0, true);
  g.add_node(make(0.75, {0, 0.05, 1}, {1.2, 1.8, 0.1}, 0.85), false);
  g.add_node(make(-1.1, {0.1, 0, 1}, {-2.3, 1.1, 0.2}, 1.2), false);
  PoseGraphOptions options;
  g.add_edge(edge(0, 1, T0, T1, 60, 0.01, rng), options);
  g.add_edge(edge(1, 2, T1, T2, 60, 0.01, rng), options);
  g.add_edge(edge(0, 2, T0, T2, 60, 0.01, rng), options);
  // One grossly wrong pair: the Cauchy loss must keep it from pulling.
  PoseGraphEdge bad = edge(0, 2, T0, T2, 3, 0.01, rng);
  bad.pairs[0].a += Eigen::Vector3d(2, 0, 0);
  g.add_edge(bad, options);
  const PoseGraphSummary s = g.optimise(options);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.final_cost, s.initial_cost);
  const Sim3Difference d0 = difference(g.node(0), T0);
  EXPECT_EQ(d0.translation, 0.0);
  for (const auto& [i, truth] : {std::pair<std::size_t, Sim3>{1, T1}, {2, T2}}) {
    const Sim3Difference d = difference(g.node(i), truth);
    EXPECT_LT(d.rotation_rad * 180 / std::numbers::pi, 0.1) << "node " << i;
    EXPECT_LT(d.log_scale, 0.002) << "node " << i;
    EXPECT_LT(d.translation, 0.01) << "node " << i;
  }
}

}  // namespace
}  // namespace aploop::fleet
