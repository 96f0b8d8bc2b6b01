// Faults injected from the command line (`robot run --faults`): the list
// parses and prints back the same, every bad entry is one line naming it;
// the builder applies the faults where the imu and camera nodes read their
// devices (an IMU turning NaN is the imu node's handled fault, a camera that
// stops delivers nothing and is not asked again), and a fault that reaches
// no node is an error; the run report names each injection with what
// followed it, and splits the exposure -> motor latency into its stages.

#include "aploop/robot/fault_plan.hpp"

#include <gtest/gtest.h>

#include "aploop/robot/camera_fault.hpp"
#include "aploop/robot/robot.hpp"
#include "aploop/robot/run_report.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using namespace std::chrono_literals;
using testing::error_of;

TEST(FaultPlan, ParsesAndPrintsBack) {
  const FaultPlan p = parse_fault_plan("imu-nan@5s, camera-stop@8.5,imu-stop@0");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], (InjectedFault{InjectedFaultKind::kImuNan, 5.0}));
  EXPECT_EQ(p[1], (InjectedFault{InjectedFaultKind::kCameraStop, 8.5}));
  EXPECT_EQ(p[2], (InjectedFault{InjectedFaultKind::kImuStop, 0.0}));
  EXPECT_EQ(to_string(p), "imu-nan@5s,camera-stop@8.5s,imu-stop@0s");
  EXPECT_EQ(parse_fault_plan(to_string(p)), p);
  EXPECT_EQ(describe(p[1]), "camera-stop at 8.5 s");
  EXPECT_TRUE(parse_fault_plan("none").empty());
  EXPECT_TRUE(parse_fault_plan("").empty());
  EXPECT_EQ(to_string(FaultPlan{}), "none");
}

TEST(FaultPlan, EveryBadEntryIsOneLineNamingIt) {
  auto error = [](const char* text) { return error_of([&] { parse_fault_plan(text); }); };
  EXPECT_EQ(error("imu-nun@5s"),
            "--faults: unknown fault 'imu-nun' (kinds: imu-nan, imu-stop, camera-stop)");
  EXPECT_EQ(error("imu-nan"),
            "--faults: 'imu-nan' is not KIND@SECONDS (e.g. imu-nan@5s; kinds: imu-nan, imu-stop, "
            "camera-stop)");
  for (const char* bad : {"imu-nan@", "imu-nan@s", "imu-nan@-1s", "imu-nan@5x", "imu-nan@inf",
                          "imu-nan@nan", "imu-nan@1e999", "imu-nan@5ss", "imu-nan@ 5"})
    EXPECT_EQ(error(bad), "--faults: time of '" + std::string(bad) +
                              "' must be seconds >= 0 on the run's clock (e.g. 5s)")
        << bad;
  EXPECT_EQ(error("imu-nan@1,imu-stop@2,imu-nan@3"), "--faults: 'imu-nan' is given twice");
  EXPECT_EQ(error("imu-nan@1,"),
            "--faults: '' is not KIND@SECONDS (e.g. imu-nan@5s; kinds: imu-nan, imu-stop, "
            "camera-stop)");
  EXPECT_EQ(parse_fault_plan("imu-nan@-0")[0].at_s, 0.0);
  EXPECT_FALSE(std::signbit(parse_fault_plan("imu-nan@-0")[0].at_s));  // prints as 0s
}

const SimWorld& fault_world() {
  static const SimWorld w("indoor", sim::Preset::kShort);
  return w;
}

constexpr const char* kImuBot = R"(format: aploop-robot 1
name: imubot
devices:
  imu: {type: sim_imu, rate_hz: 200, noise: false}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200, timeout_s: 0.1}
connections: []
)";

TEST(FaultPlan, AnInjectedNanIsTheImuNodesHandledFault) {
  auto clock = std::make_shared<SimClock>();
  BuildOptions o{
      clock, &fault_world(), {}, parse_fault_plan("imu-nan@0.098s")};  // the sample at 0.1 s
  auto robot = Robot::build(kImuBot, "imubot.yaml", o);
  Graph& g = robot->graph();
  testing::Lockstep driver(*clock, 2, [&g] { return g.idle(); });  // the IMU node and run()
  const RunSummary s = testing::within(30s, "graph run", [&] { return g.run({0.3}); });
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].source, "imu_reader");
  EXPECT_EQ(s.faults[0].what, "simulated IMU at 200 Hz: non-finite sample at t = 0.1 s: IMU lost");
  EXPECT_FALSE(s.faults[0].fatal);
  EXPECT_EQ(s.stop_reason, "duration");
}

TEST(FaultPlan, AFaultThatReachesNoNodeIsAnError) {
  BuildOptions o{std::make_shared<SimClock>(),
                 &fault_world(),
                 {},
                 parse_fault_plan("imu-stop@1,camera-stop@2s")};
  EXPECT_EQ(error_of([&] { Robot::build(kImuBot, "imubot.yaml", o); }),
            "--faults camera-stop@2s: imubot.yaml has no camera node to inject it into");
}

// Counts the frames it is asked for.
class CountingCamera final : public vo::FrameSource {
 public:
  std::optional<vo::Frame> next() override {
    ++asked;
    return vo::Frame{};
  }
  [[nodiscard]] std::string describe() const override { return "counting camera"; }
  int asked = 0;
};

TEST(FaultyCamera, DeliversNothingFromItsTimeOnAndNoLongerAsks) {
  SimClock clock;
  auto inner = std::make_shared<CountingCamera>();
  FaultyCamera camera(inner, clock, 1.0);
  EXPECT_TRUE(camera.next().has_value());
  clock.advance_to(0.999);
  EXPECT_TRUE(camera.next().has_value());
  clock.advance_to(1.0);
  EXPECT_FALSE(camera.next().has_value());
  clock.advance_to(5.0);
  EXPECT_FALSE(camera.next().has_value());
  EXPECT_EQ(inner->asked, 2);
  EXPECT_EQ(camera.describe(), "counting camera");
}

TEST(RunReport, NamesEachInjectionWithTheFaultsThatFollowed) {
  RunSummary s;
  s.faults = {{"imu_reader", "IMU lost", 4.003, false},
              {"controller", "IMU lost (estimate 0.1 s old): hovering", 4.1, false},
              {"controller", "landed: motors off", 7.5, false}};
  s.injected = parse_fault_plan("imu-nan@4s,camera-stop@7s,imu-stop@9s");
  EXPECT_EQ(format_injected_faults(s),
            "injected: imu-nan at 4 s -> imu_reader at 4.003 s: IMU lost; controller at 4.100 s: "
            "IMU lost (estimate 0.1 s old): hovering\n"
            "injected: camera-stop at 7 s -> controller at 7.500 s: landed: motors off\n"
            "injected: imu-stop at 9 s -> nothing reported\n");
  EXPECT_NE(run_summary_json(s).find("\"fault\": \"camera-stop\""), std::string::npos);
  EXPECT_NE(format_run_summary(s).find("injected: imu-stop at 9 s -> nothing reported"),
            std::string::npos);
}

TEST(RunReport, SplitsTheLatencyIntoStagesByStamp) {
  auto node = [](const char* name, const char* kind, std::vector<double> stamps,
                 std::vector<double> lat) {
    NodeStats n;
    n.name = name;
    n.kind = kind;
    n.latency_stamps = std::move(stamps);
    n.latencies_s = std::move(lat);
    return n;
  };
  RunSummary s;
  // Frame 1.0 reaches every stage; frame 2.0 is dropped after the camera.
  s.nodes = {node("cam", "camera", {1.0, 2.0}, {0.020, 0.021}),
             node("controller", "quad_controller", {}, {}), node("evo", "evo", {1.0}, {0.025}),
             node("ekf", "evo_ekf", {1.0}, {0.026}),
             node("motor_out", "motors", {0.5, 1.0}, {0.004, 0.030})};
  const std::vector<LatencyStage> st = latency_stages(s);
  ASSERT_EQ(st.size(), 4u);
  EXPECT_EQ(st[0].from, "exposure");
  EXPECT_EQ(st[0].to, "cam");
  EXPECT_EQ(st[0].seconds, (std::vector<double>{0.020, 0.021}));
  EXPECT_EQ(st[1].from, "cam");
  EXPECT_EQ(st[1].to, "evo");
  ASSERT_EQ(st[1].seconds.size(), 1u);
  EXPECT_NEAR(st[1].seconds[0], 0.005, 1e-12);
  EXPECT_NEAR(st[2].seconds[0], 0.001, 1e-12);
  EXPECT_EQ(st[3].from, "ekf");
  ASSERT_EQ(st[3].seconds.size(), 1u);  // the motor record of 0.5 has no EKF record
  EXPECT_NEAR(st[3].seconds[0], 0.004, 1e-12);
}

}  // namespace
}  // namespace aploop::robot
