// Known geometry: SEM and access cones of small rendered scenes
// (synthetic_scene_test_util.hpp) against their exact answers.
#include <gtest/gtest.h>

#include <numbers>
#include <span>

#include "aploop/core/error.hpp"
#include "aploop/geometry/access_cone.hpp"
#include "aploop/geometry/observation.hpp"
#include "aploop/geometry/sem_extraction.hpp"
#include "synthetic_scene_test_util.hpp"

namespace aploop::geometry {
namespace {

using testing::Box;

LabelTable labels(std::vector<std::pair<std::uint32_t, std::string>> objects) {
  LabelTable t;
  t.entries.push_back({testing::kTableLabel, "table", "table"});
  for (auto& [id, name] : objects) t.entries.push_back({id, name, ""});
  return t;
}

std::vector<Cloud> views_of(const std::vector<Box>& boxes, const Eigen::Vector3d& eye,
                            const Eigen::Vector3d& target, int count = 3, double noise = 0) {
  std::vector<Cloud> v;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d e = eye + Eigen::Vector3d(0.05 * (k - count / 2), 0.0, 0.02 * k);
    v.push_back(testing::render(boxes, testing::look_at(e, target), 160, 120, 140, noise, 0.5,
                                static_cast<unsigned>(k + 1)));
  }
  return v;
}

struct Verdict {
  bool strict, relaxed;
  double iou;
};

Verdict judge(const DirectionSet& computed, const DirectionSet& truth) {
  const auto c = computed.centre();
  return {!computed.empty() && computed.is_subset_of(truth), c && truth.contains(*c),
          iou(computed, truth)};
}

TEST(Geometry, BoxOnTableHasExactlyTheUpperHalfSphereFree) {
  const std::vector<Box> boxes{{{0, 0, 0.05}, {0.05, 0.05, 0.05}, 2}};
  const auto views = views_of(boxes, {0.0, -0.8, 0.6}, {0, 0, 0.05});
  const LabelTable names = labels({{2, "box"}});
  const Observation obs = observe(views, &names, {}, "box.pcd");
  ASSERT_EQ(obs.objects.size(), 1u);
  EXPECT_NEAR(obs.table.normal.z(), 1.0, 1e-6);
  SemOptions so;
  so.noise_scale = 0;
  const SemResult sem = extract_sem(obs, so);
  const auto& s = sem.scene;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s.touching(0, 1));
  EXPECT_EQ(s.support(1), 0);
  const ConeResult ours = access_cone(obs, 0, kTable, ConeMethod::kFreeSpace, {}, sem.supports);
  EXPECT_EQ(ours.free, DirectionSet::cap(kDefaultDirectionCount, Eigen::Vector3d::UnitZ(),
                                         std::numbers::pi / 2));
  ASSERT_EQ(ours.blocking.size(), 1u);
  EXPECT_NEAR(ours.blocking[0].z(), -1.0, 1e-3);
  // The thesis's method sees only the box's front and top: its normals face
  // the sensor, not the table (the failure the spec lists for one-sided clouds).
  const ConeResult thesis = access_cone(obs, 0, kTable, ConeMethod::kThesis, {}, sem.supports);
  EXPECT_GT(thesis.samples, 0u);
}

TEST(Geometry, CubeInsideAnLBlock) {
  const Box base{{0, 0, 0.01}, {0.08, 0.06, 0.01}, 3}, wall{{0.07, 0, 0.07}, {0.01, 0.06, 0.07}, 3};
  const Box cube{{0.035, 0, 0.045}, {0.025, 0.025, 0.025}, 2};
  const auto views = views_of({base, wall, cube}, {-0.5, -0.7, 0.6}, {0, 0, 0.05});
  const LabelTable names = labels({{2, "cube"}, {3, "L-block"}});
  const Observation obs = observe(views, &names, {}, "l.pcd");
  ASSERT_EQ(obs.objects.size(), 2u);
  SemOptions so;
  so.noise_scale = 0;
  const SemResult sem = extract_sem(obs, so);
  const auto cube_i = *sem.scene.find("cube"), l_i = *sem.scene.find("L-block");
  EXPECT_TRUE(sem.scene.touching(cube_i, l_i));
  EXPECT_EQ(sem.scene.support(cube_i), static_cast<int>(l_i));
  const auto truth = testing::sweep_truth({cube}, {base, wall}, false, ConeOptions{}.travel,
                                          kDefaultDirectionCount);
  const ConeResult ours = access_cone(obs, 0, 1, ConeMethod::kFreeSpace, {}, sem.supports);
  const Verdict v = judge(ours.free, truth);
  const DirectionSet wrong = ours.free - truth;
  EXPECT_TRUE(v.strict) << wrong.count() << " free directions are blocked, e.g. "
                        << (wrong.empty() ? Eigen::Vector3d::Zero() : *wrong.centre()).transpose();
  EXPECT_TRUE(v.relaxed);
  const DirectionSet missed = truth - ours.free;
  EXPECT_GT(v.iou, 0.6) << "free " << ours.free.count() << " truth " << truth.count()
                        << ", missed around "
                        << missed.centre().value_or(Eigen::Vector3d::Zero()).transpose();
}

TEST(Geometry, KnifeInAHolder) {
  // A holder block with an 8 mm slot; a 2 mm knife stands in it, 7 cm out.
  const std::uint32_t H = 3;
  const std::vector<Box> holder{{{-0.017, 0, 0.04}, {0.013, 0.05, 0.04}, H},
                                {{0.017, 0, 0.04}, {0.013, 0.05, 0.04}, H},
                                {{0, -0.04, 0.04}, {0.004, 0.01, 0.04}, H},
                                {{0, 0.04, 0.04}, {0.004, 0.01, 0.04}, H},
                                {{0, 0, 0.005}, {0.004, 0.03, 0.005}, H}};
  const Box knife{{0, 0, 0.08}, {0.001, 0.025, 0.07}, 2};
  auto boxes = holder;
  boxes.push_back(knife);
  const LabelTable names = labels({{2, "knife"}, {H, "holder"}});
  const double travel = ConeOptions{}.travel;
  // The true cones are tiny: the knife comes out only within about 2.5 deg
  // of straight up (3 mm of play over the 7 cm inside the slot), the holder
  // leaves the knife only straight down.
  const auto truth_knife =
      testing::sweep_truth({knife}, holder, false, travel, kDefaultDirectionCount);
  const auto truth_holder =
      testing::sweep_truth(holder, {knife}, false, travel, kDefaultDirectionCount);
  EXPECT_LT(truth_knife.fraction(), 0.005);
  EXPECT_LT(truth_holder.fraction(), 0.005);
  // Without noise and with the sensor's depth noise (sigma 1.4 mm at 0.8 m,
  // half the play: the knife's points and the slot's interleave).
  for (const double noise : {0.0, 1.0}) {
    SCOPED_TRACE("noise " + std::to_string(noise));
    const auto views = views_of(boxes, {-0.6, -0.25, 0.5}, {0, 0, 0.07}, 3, noise);
    ObserveOptions oo;
    oo.voxel_size = 0.003f;
    const Observation obs = observe(views, &names, oo, "knife.pcd");
    SemOptions so;
    so.noise_scale = noise;
    const SemResult sem = extract_sem(obs, so);
    const auto k = *sem.scene.find("knife"), h = *sem.scene.find("holder");
    EXPECT_TRUE(sem.scene.touching(k, h));
    EXPECT_EQ(sem.scene.support(k), static_cast<int>(h));
    const int ko = static_cast<int>(*obs.find("knife")), ho = static_cast<int>(*obs.find("holder"));
    // Both cones are right (inside the true ones, not empty) and centred
    // in them: the knife is pulled out along its axis, the holder moves off
    // it along the axis the other way -- not only "never wrong".
    const ConeResult out = access_cone(obs, ko, ho, ConeMethod::kFreeSpace, {}, sem.supports);
    const Verdict v = judge(out.free, truth_knife);
    EXPECT_TRUE(v.strict) << "free " << out.free.count() << ", wrong "
                          << (out.free - truth_knife).count();
    EXPECT_TRUE(v.relaxed);
    EXPECT_TRUE(out.free.contains(Eigen::Vector3d::UnitZ()));
    const ConeResult off = access_cone(obs, ho, ko, ConeMethod::kFreeSpace, {}, sem.supports);
    const Verdict w = judge(off.free, truth_holder);
    EXPECT_TRUE(w.strict) << "free " << off.free.count() << ", wrong "
                          << (off.free - truth_holder).count();
    EXPECT_TRUE(w.relaxed);
    // The knife is blocked sideways by the holder: every horizontal
    // direction is forbidden.
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                     Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)})
      EXPECT_FALSE(out.free.contains(d)) << d.transpose();
  }
}

TEST(Geometry, HiddenBackOfAnObjectApartLeadsTowardTheOneBehind) {
  // Seen from low in front, a box shows only its front face; 6 cm behind it
  // stands a taller box. Moved 10 cm straight back, the front face alone
  // would stop short of the far box, the whole box would not: its hidden
  // back (own_back) is what reaches it.
  const Box front{{0, -0.06, 0.03}, {0.03, 0.03, 0.03}, 2},
      back{{0, 0.06, 0.06}, {0.03, 0.03, 0.06}, 3};
  const auto views = views_of({front, back}, {0.0, -0.8, 0.045}, {0, 0, 0.03}, 1);
  const LabelTable names = labels({{2, "front"}, {3, "back"}});
  const Observation obs = observe(views, &names, {}, "apart.pcd");
  SemOptions so;
  so.noise_scale = 0;
  const SemResult sem = extract_sem(obs, so);
  EXPECT_FALSE(sem.supports.touch(0, 1));
  ConeOptions co;
  co.directions = 2000;  // (enough here, and a fifth of the exact sweep's time)
  const auto truth = testing::sweep_truth({front}, {back}, false, co.travel, co.directions);
  ASSERT_FALSE(truth.contains(Eigen::Vector3d::UnitY()));
  const ConeResult ours = access_cone(obs, 0, 1, ConeMethod::kFreeSpace, co, sem.supports);
  EXPECT_TRUE(judge(ours.free, truth).relaxed);
  EXPECT_FALSE(ours.free.contains(Eigen::Vector3d::UnitY()));
  // Without A's hidden back, straight back is called free, and more of the
  // cone is wrong. (Some stays wrong with it: the lower front of the far
  // box, which the near one hides, is known to nobody.)
  ConeOptions no_back = co;
  no_back.own_back = false;
  const ConeResult visible = access_cone(obs, 0, 1, ConeMethod::kFreeSpace, no_back, sem.supports);
  EXPECT_TRUE(visible.free.contains(Eigen::Vector3d::UnitY()));
  EXPECT_LT((ours.free - truth).count(), (visible.free - truth).count());
}

TEST(Geometry, FusedViewsAreNoWorseThanEachView) {
  // Two boxes side by side, touching along x = 0, seen from the front in 10
  // slightly different poses at twice the sensor's noise (axial, and
  // lateral at occlusion edges as the sim camera has it). A moves away
  // from B freely over a half-sphere. Every single view gives a non-empty
  // cone inside the true one (17-47 % of it); pooling the ten views' points
  // made the two surfaces interleave at the contact and the fused cone
  // empty. Averaged over the views (ObserveOptions::average_views) it is
  // right again, and no smaller than the smallest single view's.
  const Box a{{-0.04, 0, 0.04}, {0.04, 0.04, 0.04}, 2}, b{{0.04, 0, 0.05}, {0.04, 0.04, 0.05}, 3};
  const double noise = 2;
  std::vector<Cloud> views;
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d eye(0.02 * (k - 5), -0.75 + 0.01 * (k % 3), 0.45 + 0.01 * k);
    views.push_back(testing::render({a, b}, testing::look_at(eye, {0, 0, 0.04}), 320, 240, 285,
                                    noise, 0.5, static_cast<unsigned>(k + 1), 0.8));
  }
  const LabelTable names = labels({{2, "a"}, {3, "b"}});
  ConeOptions co;
  co.directions = 2000;
  const auto truth = testing::sweep_truth({a}, {b}, false, co.travel, co.directions);
  SemOptions so;
  so.noise_scale = noise;
  ObserveOptions oo;
  oo.noise_scale = noise;
  const auto cone = [&](std::span<const Cloud> v, const ObserveOptions& o) {
    const Observation obs = observe(v, &names, o, "pair.pcd");
    const SemResult sem = extract_sem(obs, so);
    EXPECT_TRUE(sem.supports.touch(0, 1));
    return access_cone(obs, 0, 1, ConeMethod::kFreeSpace, co, sem.supports).free;
  };
  std::size_t smallest = co.directions;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const DirectionSet one = cone(std::span<const Cloud>(&views[k], 1), oo);
    EXPECT_TRUE(judge(one, truth).strict) << "view " << k << ": free " << one.count();
    smallest = std::min(smallest, one.count());
  }
  const DirectionSet fused = cone(views, oo);
  const Verdict v = judge(fused, truth);
  EXPECT_TRUE(v.strict) << "free " << fused.count() << ", wrong " << (fused - truth).count();
  EXPECT_TRUE(v.relaxed);
  ObserveOptions pooled = oo;
  pooled.average_views = false;
  EXPECT_GE(fused.count(), smallest);
  // (the views pooled, as before: empty here)
  EXPECT_LT(cone(views, pooled).count(), smallest);
}

TEST(Geometry, CameraFrameCloudNeedsNoZUp) {
  // The box-on-table scene expressed in the camera frame of its view, as a
  // user's real cloud is: up is then whatever the table says.
  const std::vector<Box> boxes{{{0, 0, 0.05}, {0.05, 0.05, 0.05}, 2}};
  auto views = views_of(boxes, {0.0, -0.8, 0.6}, {0, 0, 0.05}, 1);
  const Eigen::Isometry3d T_camera_world = views[0].T_cloud_sensor.inverse();
  for (auto& p : views[0].points) p = (T_camera_world * p.cast<double>()).cast<float>();
  views[0].T_cloud_sensor = Eigen::Isometry3d::Identity();
  const LabelTable names = labels({{2, "box"}});
  const Observation obs = observe(views, &names, {}, "camera.pcd");
  const Eigen::Vector3d up = T_camera_world.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(obs.table.normal.dot(up), 0.9999);
  SemOptions so;
  so.noise_scale = 0;
  const SemResult sem = extract_sem(obs, so);
  EXPECT_EQ(sem.scene.support(1), 0);
  const ConeResult ours = access_cone(obs, 0, kTable, ConeMethod::kFreeSpace, {}, sem.supports);
  EXPECT_GT(iou(ours.free, DirectionSet::cap(kDefaultDirectionCount, up, std::numbers::pi / 2)),
            0.999);
}

TEST(Geometry, MillimetreCloudIsRefused) {
  const std::vector<Box> boxes{{{0, 0, 0.05}, {0.05, 0.05, 0.05}, 2}};
  auto views = views_of(boxes, {0.0, -0.8, 0.6}, {0, 0, 0.05}, 1);
  for (auto& p : views[0].points) p *= 1000.0f;
  const LabelTable names = labels({{2, "box"}});
  try {
    (void)observe(views, &names, {}, "mm.pcd");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mm.pcd: the table is"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("millimetres"), std::string::npos) << e.what();
  }
}

TEST(Geometry, LabelWithTooFewPointsIsRefused) {
  auto views = views_of({{{0, 0, 0.05}, {0.05, 0.05, 0.05}, 2}}, {0.0, -0.8, 0.6}, {0, 0, 0.05}, 1);
  views[0].labels[0] = 7;  // one stray point of an object 7
  LabelTable names = labels({{2, "box"}, {7, "crumb"}});
  try {
    (void)observe(views, &names, {}, "few.pcd");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("few.pcd: label 7 (crumb) has only 1 point(s)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Geometry, SideBySideAndStackedSem) {
  // a and b side by side touching, c on b, d apart.
  const std::vector<Box> boxes{{{-0.05, 0, 0.04}, {0.04, 0.04, 0.04}, 2},
                               {{0.03, 0, 0.03}, {0.04, 0.04, 0.03}, 3},
                               {{0.03, 0, 0.08}, {0.02, 0.02, 0.02}, 4},
                               {{0.2, 0.05, 0.03}, {0.03, 0.03, 0.03}, 5}};
  const auto views = views_of(boxes, {0.0, -0.8, 0.6}, {0, 0, 0.05});
  const LabelTable names = labels({{2, "a"}, {3, "b"}, {4, "c"}, {5, "d"}});
  const Observation obs = observe(views, &names, {}, "s.pcd");
  SemOptions so;
  so.noise_scale = 0;
  const SemResult sem = extract_sem(obs, so);
  const auto& s = sem.scene;
  const auto i = [&](const char* n) { return *s.find(n); };
  EXPECT_TRUE(s.touching(i("a"), i("b")));
  EXPECT_TRUE(s.touching(i("b"), i("c")));
  EXPECT_FALSE(s.touching(i("a"), i("c")));
  EXPECT_FALSE(s.touching(i("d"), i("b")));
  EXPECT_EQ(s.support(i("a")), static_cast<int>(i("table")));
  EXPECT_EQ(s.support(i("b")), static_cast<int>(i("table")));
  EXPECT_EQ(s.support(i("c")), static_cast<int>(i("b")));
  EXPECT_EQ(s.support(i("d")), static_cast<int>(i("table")));
  EXPECT_FALSE(s.touching(i("c"), i("table")));
}

std::vector<Cloud> sensor_views(const std::vector<Box>& boxes, double noise) {
  // The sensor's resolution (640 x 480, f = 570 px), 3 views 5 cm apart.
  std::vector<Cloud> v;
  for (int k = 0; k < 3; ++k)
    v.push_back(testing::render(
        boxes, testing::look_at({0.05 * (k - 1), -0.8, 0.5 + 0.02 * k}, {0, 0, 0.03}), 640, 480,
        570, noise, 0.5, static_cast<unsigned>(k + 1)));
  return v;
}

TEST(Geometry, SupportThinnerThanTheNoiseBand) {
  // A cube on a 10 mm board (a plate's base, an L-block's floor), a tall box
  // standing on the table against the board's side. At the sensor's noise
  // tau is about 15 mm, more than the board is thick: the cube's lowest
  // voxel is within tau of the table, and the board does not reach lower
  // than the cube by tau. The cube rests on the board, not on the table.
  const std::vector<Box> boxes{{{0, 0, 0.005}, {0.05, 0.05, 0.005}, 2},
                               {{0, 0, 0.025}, {0.015, 0.015, 0.015}, 3},
                               {{0.08, 0, 0.04}, {0.03, 0.03, 0.04}, 4}};
  const LabelTable names = labels({{2, "board"}, {3, "cube"}, {4, "tall"}});
  const Observation obs = observe(sensor_views(boxes, 1.0), &names, {}, "s.pcd");
  const SemResult sem = extract_sem(obs, {});
  const auto& s = sem.scene;
  const auto i = [&](const char* n) { return *s.find(n); };
  EXPECT_GT(sem.contacts.front().threshold, 0.010);  // the band is wider than the board
  EXPECT_EQ(s.support(i("cube")), static_cast<int>(i("board")));
  EXPECT_FALSE(s.touching(i("cube"), i("table")));
  EXPECT_TRUE(s.touching(i("cube"), i("board")));
  EXPECT_EQ(s.support(i("board")), static_cast<int>(i("table")));
  EXPECT_EQ(s.support(i("tall")), static_cast<int>(i("table")));  // beside the board, not on it
  EXPECT_TRUE(s.touching(i("tall"), i("board")));
}

TEST(Geometry, GapSeenThroughIsNotAContact) {
  // Two boxes 10 mm apart, closer than tau at the sensor's noise (about
  // 15 mm), and a third one touching the second. The views see the table
  // through the gap: not touching; the contact stays.
  const std::vector<Box> boxes{{{-0.045, 0, 0.03}, {0.03, 0.03, 0.03}, 2},
                               {{0.025, 0, 0.03}, {0.03, 0.03, 0.03}, 3},
                               {{0.085, 0, 0.03}, {0.03, 0.03, 0.03}, 4}};
  const LabelTable names = labels({{2, "a"}, {3, "b"}, {4, "c"}});
  const Observation obs = observe(sensor_views(boxes, 1.0), &names, {}, "s.pcd");
  const auto i = [&](const SemResult& r, const char* n) { return *r.scene.find(n); };
  SemOptions closed;
  closed.open_gaps = false;
  const SemResult without = extract_sem(obs, closed);
  ASSERT_TRUE(without.scene.touching(i(without, "a"), i(without, "b")));  // within tau
  const SemResult sem = extract_sem(obs, {});
  EXPECT_FALSE(sem.scene.touching(i(sem, "a"), i(sem, "b")));
  EXPECT_TRUE(sem.scene.touching(i(sem, "b"), i(sem, "c")));
  // Without views (an unorganized cloud) nothing is seen open.
  Observation flat = obs;
  flat.views.clear();
  const SemResult blind = extract_sem(flat, {});
  EXPECT_TRUE(blind.scene.touching(i(blind, "a"), i(blind, "b")));
}

TEST(Geometry, LonePointUnderTheTableDoesNotMakeASupport) {
  // A box beside a 15 mm board, touching, both on the table; SEM at twice
  // the sensor's noise (tau about 21 mm). In one of 3 views (640 x 480, noiseless) one table
  // pixel just in front of the board carries the board's label and a depth
  // 12 mm under the table plane: a noise tail at an occlusion edge (lateral
  // noise gives the pixel the board's label, axial noise the depth; at twice
  // the noise such points lay up to 12 mm under the plane in geo1). Kept, it
  // made the board reach lower than the box by more than a voxel, and the
  // thin-support rule put the box on the board. The other views see the
  // table in front of that point and no view confirms it, so the fused
  // views drop it (ObserveOptions::drop_unconfirmed).
  const Box box{{-0.04, 0, 0.03}, {0.04, 0.04, 0.03}, 2},
      board{{0.06, 0, 0.0075}, {0.06, 0.04, 0.0075}, 3};
  auto views = sensor_views({box, board}, 0);
  Cloud& v0 = views[0];
  const Eigen::Vector3f eye = v0.viewpoint();
  std::size_t tail = v0.size();  // the table point nearest the board's front, in front of it
  for (std::size_t k = 0; k < v0.size(); ++k) {
    const Eigen::Vector3f& p = v0.points[k];
    if (v0.labels[k] == testing::kTableLabel && p.x() > 0.04f && p.x() < 0.08f &&
        p.y() < -0.0405f && (tail == v0.size() || p.y() > v0.points[tail].y()))
      tail = k;
  }
  ASSERT_LT(tail, v0.size());
  const Eigen::Vector3f ray = v0.points[tail] - eye;  // the table point is at z = 0
  v0.points[tail] = eye + ray * (1 + 0.012f / eye.z());
  v0.labels[tail] = 3;
  ASSERT_NEAR(v0.points[tail].z(), -0.012f, 1e-4f);
  const LabelTable names = labels({{2, "box"}, {3, "board"}});
  SemOptions so;
  so.noise_scale = 2;
  ObserveOptions oo;
  oo.noise_scale = 2;
  const auto support_of_box = [&](const ObserveOptions& o) {
    const SemResult sem = extract_sem(observe(views, &names, o, "pair.pcd"), so);
    const auto& s = sem.scene;
    EXPECT_TRUE(s.touching(*s.find("box"), *s.find("board")));
    EXPECT_EQ(s.support(*s.find("board")), static_cast<int>(*s.find("table")));
    return s.name(static_cast<std::size_t>(s.support(*s.find("box"))));
  };
  EXPECT_EQ(support_of_box(oo), "table");
  ObserveOptions kept = oo;
  kept.drop_unconfirmed = false;
  EXPECT_EQ(support_of_box(kept), "board");  // as before
}

}  // namespace
}  // namespace aploop::geometry
