// Flight trajectories: B-spline identities, analytic vs numeric derivatives,
// flatness-based attitude, and the shapes and dynamics of every scene.
#include "aploop/sim/flight_trajectory.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::sim {
namespace {

TEST(FlightTrajectory, ReproducesConstantAndLinearDesigns) {
  // Uniform B-splines form a partition of unity and reproduce straight lines
  // (away from the held ends).
  const FlightTrajectory still([](double) { return Waypoint{{1, 2, 3}, 0.5}; }, 5.0);
  const FlightTrajectory line(
      [](double t) {
        return Waypoint{{0.3 * t, -0.2 * t, 1.0}, 0.1 * t};
      },
      10.0);
  for (double t = 0.0; t <= 5.0; t += 0.037) {
    EXPECT_LT((still.position(t) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
    EXPECT_LT(still.position(t, 1).norm(), 1e-11);
    EXPECT_NEAR(still.yaw(t), 0.5, 1e-12);
  }
  for (double t = 1.0; t <= 9.0; t += 0.037) {
    EXPECT_LT((line.position(t) - Eigen::Vector3d(0.3 * t, -0.2 * t, 1.0)).norm(), 1e-11);
    EXPECT_LT((line.position(t, 1) - Eigen::Vector3d(0.3, -0.2, 0)).norm(), 1e-10);
    EXPECT_NEAR(line.yaw(t, 1), 0.1, 1e-10);
  }
  // Hovering: level attitude with the commanded heading.
  const Eigen::Matrix3d R = still.attitude(2.0);
  EXPECT_TRUE(
      R.isApprox(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
}

TEST(FlightTrajectory, AnalyticDerivativesMatchNumericOnes) {
  const auto spec = make_scene("office", Preset::kFull, 3, false);
  const FlightTrajectory traj(spec.design, spec.duration);
  const double h = 1e-4;
  for (double t = 0.5; t < traj.duration() - 0.5; t += 1.37) {
    for (int d = 1; d <= 3; ++d) {
      const Eigen::Vector3d numeric =
          (traj.position(t + h, d - 1) - traj.position(t - h, d - 1)) / (2 * h);
      EXPECT_LT((traj.position(t, d) - numeric).norm(), 1e-5 * (1 + numeric.norm()))
          << "order " << d << " t " << t;
    }
    const double yaw_rate = (traj.yaw(t + h) - traj.yaw(t - h)) / (2 * h);
    EXPECT_NEAR(traj.yaw(t, 1), yaw_rate, 1e-6);
  }
}

TEST(FlightTrajectory, AttitudeFollowsThrustAndBodyRatesAreConsistent) {
  const auto spec = make_scene("circle-heading", Preset::kFull, 1, false);
  const FlightTrajectory traj(spec.design, spec.duration);
  for (double t = 0.3; t < traj.duration(); t += 0.71) {
    const FlightState s = traj.state(t);
    const Eigen::Matrix3d R = s.T_world_body.linear();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d thrust =
        (s.acceleration_world + Eigen::Vector3d(0, 0, kGravity)).normalized();
    EXPECT_LT((R.col(2) - thrust).norm(), 1e-12);  // z_body along the thrust
    // w ~= log(R(t)^T R(t + dt)) / dt, to first order in dt.
    const double dt = 1e-5;
    const Eigen::AngleAxisd step(R.transpose() * traj.attitude(t + dt));
    const Eigen::Vector3d numeric = step.axis() * step.angle() / dt;
    EXPECT_LT((numeric - s.angular_velocity_body).norm(), 1e-3 * (1 + numeric.norm())) << t;
  }
}

TEST(FlightTrajectory, ScenesHaveTheirDesignedShapes) {
  // indoor: a 3 m circle flown 3 times, ending where it started (with the
  // wobble of a real flight too: it fades out before the end).
  {
    const auto wobbly = make_scene("indoor", Preset::kFull, 5, false);
    const FlightTrajectory tw(wobbly.design, wobbly.duration);
    EXPECT_LT((tw.position(0) - tw.position(tw.duration())).norm(), 1e-9);
  }
  const auto indoor = make_scene("indoor", Preset::kFull, 0, false);
  const FlightTrajectory ti(indoor.design, indoor.duration);
  EXPECT_NEAR(ti.path_length(), 3 * std::numbers::pi * 3.0, 0.1);
  EXPECT_LT((ti.position(0) - ti.position(ti.duration())).norm(), 1e-9);
  // office: 19.4 m in 38.4 s, landing at the start.
  const auto office = make_scene("office", Preset::kFull, 0, false);
  const FlightTrajectory to(office.design, office.duration);
  EXPECT_NEAR(to.duration(), 38.4, 1e-9);
  EXPECT_NEAR(to.path_length(), 19.4, 0.25);
  EXPECT_LT((to.position(0) - to.position(to.duration())).norm(), 1e-9);
  EXPECT_LT(to.position(0).z(), 0.1);
  // urban canyon: about 400 m with height changes.
  const auto urban = make_scene("urban-canyon", Preset::kFull, 1, false);
  const FlightTrajectory tu(urban.design, urban.duration);
  EXPECT_NEAR(tu.path_length(), 400.0, 10.0);
  double zmin = 1e9, zmax = -1e9;
  for (double t = 0; t < tu.duration(); t += 0.5) {
    zmin = std::min(zmin, tu.position(t).z());
    zmax = std::max(zmax, tu.position(t).z());
  }
  EXPECT_GT(zmax - zmin, 3.0);
  // The tracked flights.
  const std::pair<const char*, double> lengths[] = {{"line", 2.0},
                                                    {"liftoff", 1.5},
                                                    {"square-heading", 8.0},
                                                    {"square-fixed", 8.0},
                                                    {"circle-heading", 2 * std::numbers::pi},
                                                    {"circle-fixed", 2 * std::numbers::pi}};
  for (const auto& [name, length] : lengths) {
    const auto s = make_scene(name, Preset::kFull, 0, false);  // seed 0: no wobble
    const FlightTrajectory t(s.design, s.duration);
    EXPECT_NEAR(t.path_length(), length, 0.01 * length) << name;
  }
  // Heading along the path turns; fixed heading does not.
  const auto sq = make_scene("square-fixed", Preset::kFull, 1, false);
  const FlightTrajectory tf(sq.design, sq.duration);
  const auto sqh = make_scene("square-heading", Preset::kFull, 1, false);
  const FlightTrajectory th(sqh.design, sqh.duration);
  EXPECT_LT(std::abs(tf.yaw(tf.duration()) - tf.yaw(0)), 0.05);
  EXPECT_NEAR(th.yaw(th.duration()) - th.yaw(0), 1.5 * std::numbers::pi, 0.05);
}

TEST(FlightTrajectory, DynamicsAreThoseOfASmallQuadcopter) {
  for (const auto& name : scene_names()) {
    const auto s = make_scene(name, Preset::kFull, 2, false);
    const FlightTrajectory t(s.design, s.duration);
    double amax = 0, wmax = 0, vmax = 0;
    for (double x = 0; x < t.duration(); x += 0.02) {
      const FlightState st = t.state(x);
      amax = std::max(amax, st.acceleration_world.norm());
      wmax = std::max(wmax, st.angular_velocity_body.norm());
      vmax = std::max(vmax, st.velocity_world.norm());
    }
    EXPECT_LT(amax, 6.0) << name;  // < 0.6 g
    EXPECT_LT(wmax, 3.0) << name;  // rad/s
    EXPECT_GT(vmax, 0.2) << name;  // it does fly
    EXPECT_LT(vmax, 8.0) << name;
    // Starts at rest.
    EXPECT_LT(t.state(0).velocity_world.norm(), 0.05) << name;
  }
  EXPECT_THROW(make_scene("moon", Preset::kShort), Error);
  EXPECT_THROW(parse_preset("long"), Error);
}

TEST(FlightTrajectory, ShortPresetIsAFewSeconds) {
  for (const auto& name : scene_names()) {
    const auto s = make_scene(name, Preset::kShort, 1, false);
    EXPECT_LE(s.duration, 3.2) << name;
    EXPECT_GE(s.duration, 2.0) << name;
  }
}

}  // namespace
}  // namespace aploop::sim
