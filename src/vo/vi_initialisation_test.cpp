// Visual-inertial initialisation on the simulator's noise-free flights: VO
// keyframes are the true body poses in the frame of the first keyframe with
// positions divided by a known scale, as monocular VO would report them.
#include "aploop/vo/vi_initialisation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/sim/imu.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::vo {
namespace {

struct InitCase {
  std::vector<ViKeyframe> keyframes;
  std::vector<ImuSample> imu;
  Eigen::Vector3d gravity_vo;  ///< true gravity in the VO world
  std::vector<Eigen::Vector3d> velocities_vo;
};

// Keyframes every `step` seconds over [t0, t0 + span] of `scene`, VO units =
// metres / scale, IMU at 200 Hz with a constant gyro bias.
InitCase make_case(const char* scene, double t0, double span, double step, double scale,
                   const Eigen::Vector3d& gyro_bias,
                   const Eigen::Vector3d& accel_bias = Eigen::Vector3d::Zero(),
                   const sim::ImuNoise& noise = sim::ImuNoise::none(), unsigned seed = 1) {
  const auto spec = sim::make_scene(scene, sim::Preset::kFull, 4, false);
  const sim::FlightTrajectory traj(spec.design, spec.duration);
  InitCase c;
  for (const auto& m : sim::synthesize_imu(traj, 200.0, noise, seed)) {
    c.imu.push_back({m.t, m.gyro + gyro_bias, m.accel + accel_bias});
  }
  const sim::FlightState s0 = traj.state(t0);
  const Eigen::Matrix3d R0 = s0.T_world_body.linear();
  const Eigen::Vector3d p0 = s0.T_world_body.translation();
  for (double t = t0; t <= t0 + span + 1e-9; t += step) {
    const sim::FlightState s = traj.state(t);
    c.keyframes.push_back({t, R0.transpose() * s.T_world_body.linear(),
                           R0.transpose() * (s.T_world_body.translation() - p0) / scale});
    c.velocities_vo.push_back(R0.transpose() * s.velocity_world);
  }
  c.gravity_vo = R0.transpose() * Eigen::Vector3d(0, 0, -sim::kGravity);
  return c;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
         std::numbers::pi;
}

double worst_velocity_error(const ViInitResult& r, const InitCase& c) {
  double worst = 0;
  for (std::size_t k = 0; k < c.velocities_vo.size(); ++k) {
    worst = std::max(worst, (r.velocities[k] - c.velocities_vo[k]).norm());
  }
  return worst;
}

TEST(ViInitialisation, RecoversScaleGravityAndVelocitiesOnANoiseFreeFlight) {
  const double scale = 3.7;
  for (const char* scene : {"office", "urban-canyon"}) {
    // 2.4 s of flight with keyframes at 5 Hz, as an initialisation window.
    const InitCase c = make_case(scene, 6.0, 2.4, 0.2, scale, Eigen::Vector3d::Zero());
    const ViInitResult r = initialise_visual_inertial(c.keyframes, c.imu);
    const double g_err = angle_deg(r.gravity_vo, c.gravity_vo);
    const double v_err = worst_velocity_error(r, c);
    std::printf(
        "[ figures  ] %s: scale error %.3f %%, gravity %.3f deg (|g| unrefined %.3f),"
        " worst velocity error %.4f m/s, conditioning %.2e\n",
        scene, 100 * std::abs(r.scale / scale - 1), g_err, r.gravity_unrefined, v_err,
        r.conditioning);
    EXPECT_LT(std::abs(r.scale / scale - 1), 0.01) << scene;
    EXPECT_LT(g_err, 1.0) << scene;
    EXPECT_NEAR(r.gravity_unrefined, sim::kGravity, 0.02 * sim::kGravity) << scene;
    EXPECT_LT(v_err, 0.02) << scene;
    EXPECT_LT(r.gyro_bias.norm(), 1e-4) << scene;
    // The world rotation puts gravity on -z.
    EXPECT_LT(angle_deg(r.R_world_vo * r.gravity_vo, Eigen::Vector3d(0, 0, -1)), 1e-6);
  }
}

TEST(ViInitialisation, RecoversAnInjectedGyroBias) {
  const double scale = 0.8;
  const Eigen::Vector3d bias(0.01, -0.015, 0.008);  // rad/s, three MEMS sigmas
  const InitCase c = make_case("office", 10.0, 2.4, 0.2, scale, bias);
  const ViInitResult r = initialise_visual_inertial(c.keyframes, c.imu);
  std::printf(
      "[ figures  ] injected gyro bias %.4f rad/s: error %.2e rad/s, rotation RMS %.2e rad,"
      " scale error %.3f %%, gravity %.3f deg\n",
      bias.norm(), (r.gyro_bias - bias).norm(), r.rotation_rms, 100 * std::abs(r.scale / scale - 1),
      angle_deg(r.gravity_vo, c.gravity_vo));
  // Bound: the noise-free rotation preintegration error is ~2e-5 rad over a
  // second (ImuPreintegration test), so a bias error above 1e-4 rad/s would
  // be a modelling error, not integration round-off.
  EXPECT_LT((r.gyro_bias - bias).norm(), 1e-4);
  EXPECT_LT(r.rotation_rms, 1e-4);
  EXPECT_LT(std::abs(r.scale / scale - 1), 0.01);
  EXPECT_LT(angle_deg(r.gravity_vo, c.gravity_vo), 1.0);
  // Ignoring the bias leaves rotation residuals of bias * 0.2 s per pair.
  ViInitOptions no_bias;
  no_bias.gyro_iterations = 0;
  const ViInitResult r0 = initialise_visual_inertial(c.keyframes, c.imu, no_bias);
  EXPECT_GT(r0.rotation_rms, 0.5 * bias.norm() * 0.2);
  // Starting from the true bias, one step keeps it.
  ViInitOptions one;
  one.gyro_iterations = 1;
  EXPECT_LT((initialise_visual_inertial(c.keyframes, c.imu, one, bias).gyro_bias - bias).norm(),
            1e-4);
}

TEST(ViInitialisation, ConstantVelocityLeavesScaleUnobservable) {
  // Straight, level, unaccelerated flight: the accelerometer sees only
  // gravity, so any scale fits (with velocities scaled along).
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 800; ++k) imu.push_back({0.005 * k, {0, 0, 0}, {0, 0, sim::kGravity}});
  std::vector<ViKeyframe> kf;
  for (int k = 0; k <= 10; ++k) {
    kf.push_back({0.3 * k, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3 * k, 0, 0)});
  }
  try {
    initialise_visual_inertial(kf, imu);
    ADD_FAILURE() << "constant velocity accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not make scale and gravity observable"),
              std::string::npos)
        << e.what();
  }
  const InitCase c = make_case("office", 6.0, 2.4, 0.2, 1.0, Eigen::Vector3d::Zero());
  EXPECT_GT(initialise_visual_inertial(c.keyframes, c.imu).conditioning,
            ViInitOptions{}.min_conditioning);
}

TEST(ViInitialisation, RefinementEstimatesTheAccelerometerBias) {
  // An accelerometer bias of 0.1-0.15 m/s^2 (2-3 MEMS sigmas) that the
  // linear steps ignore; 4 s of the office flight.
  const double scale = 2.0;
  const Eigen::Vector3d bg(0.01, -0.015, 0.008), ba(0.1, -0.08, 0.12);
  const InitCase c = make_case("office", 6.0, 4.0, 0.2, scale, bg, ba);
  const ViInitResult lin = initialise_visual_inertial(c.keyframes, c.imu);
  const ViRefineResult ref = refine_visual_inertial(c.keyframes, c.imu, lin);
  const double lin_err = std::abs(lin.scale / scale - 1);
  const double ref_err = std::abs(ref.state.scale / scale - 1);
  std::printf(
      "[ figures  ] accel bias %.3f m/s^2: linear scale error %.3f %%, gravity %.3f deg;"
      " refined %.3f %%, %.3f deg, accel bias error %.4f m/s^2, gyro bias error %.1e,"
      " cost %.3g -> %.3g\n",
      ba.norm(), 100 * lin_err, angle_deg(lin.gravity_vo, c.gravity_vo), 100 * ref_err,
      angle_deg(ref.state.gravity_vo, c.gravity_vo), (ref.accel_bias - ba).norm(),
      (ref.state.gyro_bias - bg).norm(), ref.cost_before, ref.cost_after);
  EXPECT_LT(ref.cost_after, ref.cost_before);
  EXPECT_LT(ref_err, 0.01);
  EXPECT_LT(ref_err, lin_err);
  EXPECT_LT(angle_deg(ref.state.gravity_vo, c.gravity_vo), 1.0);
  EXPECT_LT((ref.accel_bias - ba).norm(), 0.5 * ba.norm());
  EXPECT_LT(worst_velocity_error(ref.state, c), worst_velocity_error(lin, c));
  // Declaring VO position noise widens the scale's uncertainty and, on
  // exact poses, still finds the bias.
  ViRefineOptions noisy_vo;
  noisy_vo.vo_position_sigma = 0.02;
  const ViRefineResult wide = refine_visual_inertial(c.keyframes, c.imu, lin, {}, noisy_vo);
  std::printf(
      "[ figures  ] with vo_position_sigma 0.02 m: scale error %.3f %% (sigma %.3f %%),"
      " accel bias error %.4f m/s^2\n",
      100 * std::abs(wide.state.scale / scale - 1), 100 * wide.scale_sigma / scale,
      (wide.accel_bias - ba).norm());
  EXPECT_GT(wide.scale_sigma, 2 * ref.scale_sigma);
  EXPECT_LT(std::abs(wide.state.scale - scale), 3 * wide.scale_sigma);
  noisy_vo.vo_position_sigma = -1;
  EXPECT_EQ(noisy_vo.validate(), "vi_refine.vo_position_sigma = -1: must be >= 0");
}

TEST(ViInitialisation, NoisyImuScaleErrorWithinItsOwnUncertainty) {
  // The simulator's MEMS IMU (white noise, random-walk biases drawn with
  // sigma 0.005 rad/s and 0.05 m/s^2) over 4 s, three seeds: the refined
  // scale error is within 3 of its own predicted sigmas, gravity within 1
  // degree, and refinement beats the linear solve.
  for (unsigned seed : {1u, 2u, 3u}) {
    const double scale = 1.5;
    const InitCase c = make_case("office", 6.0, 4.0, 0.2, scale, Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Zero(), sim::ImuNoise{}, seed);
    const ViInitResult lin = initialise_visual_inertial(c.keyframes, c.imu);
    const ViRefineResult ref = refine_visual_inertial(c.keyframes, c.imu, lin);
    const double err = ref.state.scale - scale;
    std::printf(
        "[ figures  ] noisy IMU seed %u, 4 s: linear scale error %.3f %%, refined %.3f %%"
        " (predicted sigma %.3f %%), gravity %.3f deg\n",
        seed, 100 * std::abs(lin.scale / scale - 1), 100 * std::abs(err) / scale,
        100 * ref.scale_sigma / scale, angle_deg(ref.state.gravity_vo, c.gravity_vo));
    EXPECT_LT(std::abs(err), 3 * ref.scale_sigma) << seed;
    EXPECT_LT(std::abs(err), std::abs(lin.scale - scale)) << seed;
    EXPECT_LT(angle_deg(ref.state.gravity_vo, c.gravity_vo), 1.0) << seed;
  }
}

TEST(ViInitialisation, RejectsTooFewOrUnorderedKeyframes) {
  const InitCase c = make_case("office", 6.0, 0.4, 0.2, 1.0, Eigen::Vector3d::Zero());
  ASSERT_EQ(c.keyframes.size(), 3u);
  std::vector<ViKeyframe> two(c.keyframes.begin(), c.keyframes.begin() + 2);
  EXPECT_THROW(initialise_visual_inertial(two, c.imu), Error);
  std::vector<ViKeyframe> swapped = c.keyframes;
  std::swap(swapped[1], swapped[2]);
  EXPECT_THROW(initialise_visual_inertial(swapped, c.imu), Error);
  ViInitOptions bad;
  bad.gravity = 0;
  EXPECT_EQ(bad.validate(), "vi_init.gravity = 0: must be > 0");
}

}  // namespace
}  // namespace aploop::vo
