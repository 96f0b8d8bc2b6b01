// aploop topic: ROS 2's `ros2 topic` on our DDS transport — list, info,
// echo, hz and pub on the domain of ROS_DOMAIN_ID, without a ROS installation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>
#include <thread>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/message_types.hpp"
#include "aploop/fleet/message_yaml.hpp"
#include "command.hpp"
#include "fleet_cli.hpp"

namespace aploop::cli::cmd_topic {
namespace {

namespace fleet = aploop::fleet;
using Steady = std::chrono::steady_clock;

// Fixed decimals, as ros2 topic hz prints its figures.
struct TopicArgs {
  std::string topic, type, values = "{}", qos;
  double timeout = 0.0, rate = 1.0, duration = 0.0;
  long long count = 0;
  std::size_t window = 10000, wait_matching = 0;
  bool show_types = false, verbose = false, all = false, full_arrays = false, stamp = false;
};

std::unique_ptr<fleet::Transport> open_transport() {
  return fleet::make_dds_transport({});  // domain from ROS_DOMAIN_ID
}

fleet::Qos reader_qos(const std::string& profile) { return aploop::cli::listener_qos(profile); }

// The topic's type: --type, else what discovery reports (waiting up to
// `timeout`, 0: until Ctrl-C). "" when not found.
std::string topic_type(fleet::Transport& t, const std::string& name, const TopicArgs& a) {
  if (!a.type.empty()) return a.type;
  const auto start = Steady::now();
  bool warned = false;
  while (!g_interrupted) {
    for (const fleet::TopicInfo& info : t.discover(0.0))
      if (info.name == name && info.publishers > 0 && !info.types.empty()) return info.types[0];
    if (a.timeout > 0 && seconds_since(start) >= a.timeout) break;
    if (!warned && seconds_since(start) > 1.0) {
      std::cerr << "aploop topic: waiting for a publisher of " << name << " on " << t.describe()
                << "\n";
      warned = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return "";
}

// Runs `body<T>()` for the type named `type`; false when aploop has no such type.
template <class F>
bool with_type(const std::string& type, F&& body) {
  return fleet::visit_message_type(type, std::forward<F>(body));
}

std::string known_types() { return join(fleet::message_type_names()); }

void setup_list(CLI::App& parent, aploop::cli::Context& ctx) {
  auto a = std::make_shared<TopicArgs>();
  a->timeout = 1.0;
  auto* cmd = parent.add_subcommand("list", "Topics on the domain, from DDS discovery");
  cmd->footer(
      "Listens to discovery for --timeout seconds, then prints one topic per line (ROS 2\n"
      "topics only, unless --all). The domain is ROS_DOMAIN_ID (default 0), as in ROS 2.\n"
      "Example: aploop topic list -t\n"
      "         ROS_DOMAIN_ID=7 aploop topic list -v --timeout 2");
  cmd->add_flag("-t,--show-types", a->show_types, "Print each topic's type");
  cmd->add_flag("-v,--verbose", a->verbose, "Print types and publisher/subscriber counts");
  cmd->add_flag("-a,--all", a->all, "Also list DDS topics that are not ROS 2 topics");
  cmd->add_option("--timeout", a->timeout, "Seconds of discovery before listing")
      ->capture_default_str();
  cmd->callback([a, &ctx] {
    aploop::require(std::isfinite(a->timeout) && a->timeout >= 0, "--timeout: must be >= 0");
    auto t = open_transport();
    for (const fleet::TopicInfo& info : t->discover(a->timeout)) {
      if (!a->all && info.name == info.dds_name) continue;
      std::cout << info.name;
      if (a->show_types || a->verbose) std::cout << " [" << join(info.types) << "]";
      if (a->verbose)
        std::cout << " " << info.publishers << " publisher" << (info.publishers == 1 ? "" : "s")
                  << ", " << info.subscribers << " subscriber"
                  << (info.subscribers == 1 ? "" : "s");
      std::cout << "\n";
    }
    (void)ctx;
  });
}

void setup_info(CLI::App& parent, aploop::cli::Context& ctx) {
  auto a = std::make_shared<TopicArgs>();
  a->timeout = 1.0;
  auto* cmd = parent.add_subcommand("info", "Type and endpoint counts of one topic");
  cmd->footer(
      "Prints 'Type:', 'Publisher count:' and 'Subscription count:' as ros2 topic info, after\n"
      "--timeout seconds of discovery; exits 1 when the topic is not on the domain.\n"
      "Example: aploop topic info /wheelpi1/pose");
  cmd->add_option("TOPIC", a->topic, "ROS 2 topic name")->required();
  cmd->add_option("--timeout", a->timeout, "Seconds of discovery")->capture_default_str();
  cmd->callback([a, &ctx] {
    aploop::require(std::isfinite(a->timeout) && a->timeout >= 0, "--timeout: must be >= 0");
    auto t = open_transport();
    const std::string name = t->resolve(a->topic);
    for (const fleet::TopicInfo& info : t->discover(a->timeout)) {
      if (info.name != name) continue;
      std::cout << "Type: " << join(info.types) << "\n"
                << "Publisher count: " << info.publishers << "\n"
                << "Subscription count: " << info.subscribers << "\n";
      return;
    }
    std::cerr << "aploop topic info: " << name << " is not on " << t->describe() << "\n";
    ctx.exit_code = aploop::cli::kExitNegative;
  });
}

void setup_echo(CLI::App& parent, aploop::cli::Context& ctx) {
  auto a = std::make_shared<TopicArgs>();
  auto* cmd = parent.add_subcommand("echo", "Print the messages of a topic");
  cmd->footer(
      "Prints each message as YAML followed by '---', as ros2 topic echo. The type comes\n"
      "from discovery unless --type names it. Exits 1 when no publisher or no message\n"
      "appears within --timeout (0: wait until Ctrl-C).\n"
      "Example: aploop topic echo /wheelpi1/pose --count 3\n"
      "         aploop topic echo /imu --type sensor_msgs/msg/Imu --timeout 5");
  cmd->add_option("TOPIC", a->topic, "ROS 2 topic name")->required();
  cmd->add_option("--type", a->type, "Message type (default: from discovery)");
  cmd->add_option("--count", a->count, "Stop after this many messages (0: never)")
      ->capture_default_str();
  cmd->add_option("--timeout", a->timeout,
                  "Seconds without a publisher or message before giving up")
      ->capture_default_str();
  cmd->add_option("--qos-profile", a->qos, "default or sensor_data (default: best-effort)");
  cmd->add_flag("--full-arrays", a->full_arrays, "Print long arrays element by element");
  cmd->callback([a, &ctx] {
    aploop::require(a->count >= 0, "--count: must be >= 0");
    aploop::require(std::isfinite(a->timeout) && a->timeout >= 0, "--timeout: must be >= 0");
    const fleet::Qos qos = reader_qos(a->qos);
    auto t = open_transport();
    const std::string name = t->resolve(a->topic);
    if (!a->type.empty())
      aploop::require(
          with_type(a->type, []<class T>() {}),
          "--type '" + a->type + "': unknown message type (known: " + known_types() + ")");
    SigintScope sigint;
    const std::string type = topic_type(*t, name, *a);
    if (type.empty()) {
      if (!g_interrupted)
        std::cerr << "aploop topic echo: no publisher of " << name << " on " << t->describe()
                  << " within " << aploop::format_number(a->timeout) << " s\n";
      ctx.exit_code = aploop::cli::kExitNegative;
      return;
    }
    fleet::YamlOptions yaml;
    if (a->full_arrays) yaml.max_array = 0;
    long long printed = 0;
    const bool known = with_type(type, [&]<class T>() {
      auto sub = t->subscribe<T>(name, qos);
      auto last = Steady::now();
      while (!g_interrupted && (a->count == 0 || printed < a->count)) {
        if (!sub.wait(0.1)) {
          if (a->timeout > 0 && seconds_since(last) >= a->timeout) break;
          continue;
        }
        last = Steady::now();
        for (const T& m : sub.take()) {
          std::cout << fleet::to_yaml(m, yaml) << "---" << std::endl;
          if (++printed == a->count) break;
        }
      }
    });
    if (!known) {
      std::cerr << "aploop topic echo: " << name << " has type " << type
                << ", which aploop cannot decode (known: " << known_types() << ")\n";
      ctx.exit_code = aploop::cli::kExitNegative;
    } else if (a->count > 0 && printed < a->count && !g_interrupted) {
      std::cerr << "aploop topic echo: " << printed << " of " << a->count << " messages on " << name
                << " within the timeout\n";
      ctx.exit_code = aploop::cli::kExitNegative;
    }
  });
}

// One report of `ros2 topic hz`: rate over the window and the spread of
// the periods between arrivals.
void print_rate(const std::deque<double>& arrivals) {
  std::vector<double> periods;
  for (std::size_t i = 1; i < arrivals.size(); ++i)
    periods.push_back(arrivals[i] - arrivals[i - 1]);
  double mean = 0;
  for (double p : periods) mean += p;
  mean /= static_cast<double>(periods.size());
  double var = 0;
  for (double p : periods) var += (p - mean) * (p - mean);
  const double std_dev = std::sqrt(var / static_cast<double>(periods.size()));
  const auto [lo, hi] = std::minmax_element(periods.begin(), periods.end());
  std::cout << "average rate: " << format_fixed(1.0 / mean, 3) << "\n"
            << "\tmin: " << format_fixed(*lo, 3) << "s max: " << format_fixed(*hi, 3)
            << "s std dev: " << format_fixed(std_dev, 5) << "s window: " << arrivals.size()
            << std::endl;
}

void setup_hz(CLI::App& parent, aploop::cli::Context& ctx) {
  auto a = std::make_shared<TopicArgs>();
  auto* cmd = parent.add_subcommand("hz", "Print the publishing rate of a topic");
  cmd->footer(
      "Every second: the average rate over the last --window messages and the min, max and\n"
      "standard deviation of the periods between them (arrival times here), as ros2 topic\n"
      "hz. Runs until Ctrl-C or --duration; exits 1 when fewer than two messages arrived.\n"
      "Example: aploop topic hz /wheelpi1/imu --window 100 --duration 5");
  cmd->add_option("TOPIC", a->topic, "ROS 2 topic name")->required();
  cmd->add_option("--type", a->type, "Message type (default: from discovery)");
  cmd->add_option("--window", a->window, "Messages in the rate window")->capture_default_str();
  cmd->add_option("--duration", a->duration, "Seconds to measure (0: until Ctrl-C)")
      ->capture_default_str();
  cmd->add_option("--timeout", a->timeout, "Seconds to wait for a publisher (0: until Ctrl-C)")
      ->capture_default_str();
  cmd->add_option("--qos-profile", a->qos, "default or sensor_data (default: best-effort)");
  cmd->callback([a, &ctx] {
    aploop::require(a->window >= 2, "--window: must be >= 2");
    aploop::require(std::isfinite(a->duration) && a->duration >= 0, "--duration: must be >= 0");
    aploop::require(std::isfinite(a->timeout) && a->timeout >= 0, "--timeout: must be >= 0");
    const fleet::Qos qos = reader_qos(a->qos);
    auto t = open_transport();
    const std::string name = t->resolve(a->topic);
    SigintScope sigint;
    const auto start = Steady::now();
    const std::string type = topic_type(*t, name, *a);
    std::size_t total = 0;
    const bool known = !type.empty() && with_type(type, [&]<class T>() {
      auto sub = t->subscribe<T>(name, qos);
      std::deque<double> arrivals;
      auto next_report = Steady::now() + std::chrono::seconds(1);
      while (!g_interrupted && (a->duration == 0 || seconds_since(start) < a->duration)) {
        if (sub.wait(0.05)) {
          const double now = seconds_since(start);
          for (std::size_t n = sub.take().size(); n > 0; --n) {
            arrivals.push_back(now);
            ++total;
            if (arrivals.size() > a->window) arrivals.pop_front();
          }
        }
        if (Steady::now() >= next_report) {
          next_report += std::chrono::seconds(1);
          if (arrivals.size() >= 2)
            print_rate(arrivals);
          else
            std::cout << "no new messages" << std::endl;
        }
      }
    });
    if (!known || total < 2) {
      std::cerr << "aploop topic hz: "
                << (type.empty() ? "no publisher of " + name
                    : !known     ? name + " has type " + type + ", unknown to aploop"
                                 : std::to_string(total) + " message(s) on " + name)
                << "\n";
      ctx.exit_code = aploop::cli::kExitNegative;
    }
  });
}

void setup_pub(CLI::App& parent, aploop::cli::Context& ctx) {
  auto a = std::make_shared<TopicArgs>();
  auto* cmd = parent.add_subcommand("pub", "Publish a message on a topic at a rate");
  cmd->footer(
      "VALUES is YAML (flow or block) as for ros2 topic pub; fields not given keep the\n"
      "defaults of the .msg file. TYPE is e.g. geometry_msgs/msg/PoseStamped (or the short\n"
      "form geometry_msgs/PoseStamped). Runs until --count messages or Ctrl-C.\n"
      "Example: aploop topic pub /wheelpi1/pose geometry_msgs/msg/PoseStamped \\\n"
      "           '{header: {frame_id: map}, pose: {position: {x: 1.0, y: 2.0}}}' --rate 10\n"
      "         aploop topic pub /tf tf2_msgs/TFMessage '{transforms: [{child_frame_id: a}]}' "
      "--count 1 --wait-matching 1");
  cmd->add_option("TOPIC", a->topic, "ROS 2 topic name")->required();
  cmd->add_option("TYPE", a->type, "Message type")->required();
  cmd->add_option("VALUES", a->values, "Field values in YAML")->capture_default_str();
  cmd->add_option("-r,--rate", a->rate, "Messages per second")->capture_default_str();
  cmd->add_option("--count", a->count, "Stop after this many messages (0: never)")
      ->capture_default_str();
  cmd->add_option("-w,--wait-matching", a->wait_matching,
                  "Wait for this many matched subscriptions before publishing")
      ->capture_default_str();
  cmd->add_option("--qos-profile", a->qos, "default or sensor_data")->default_str("default");
  cmd->add_flag("--stamp", a->stamp,
                "Set header.stamp of each message to the wall-clock time (types with a header)");
  cmd->callback([a, &ctx] {
    aploop::require(std::isfinite(a->rate) && a->rate > 0 && a->rate <= 1e5,
                    "--rate: must be in (0, 100000]");
    aploop::require(a->count >= 0, "--count: must be >= 0");
    const fleet::Qos qos = a->qos.empty() ? fleet::Qos::defaults() : fleet::Qos::profile(a->qos);
    auto t = open_transport();
    const std::string name = t->resolve(a->topic);
    const bool known = with_type(a->type, [&]<class T>() {
      T message = fleet::from_yaml<T>(a->values, "VALUES");
      constexpr bool has_header = requires { message.header.stamp; };
      aploop::require(has_header || !a->stamp, "--stamp: " + a->type + " has no header");
      auto pub = t->advertise<T>(name, qos);
      SigintScope sigint;
      while (!g_interrupted && pub.matched() < a->wait_matching)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      const auto period = std::chrono::duration_cast<Steady::duration>(
          std::chrono::duration<double>(1.0 / a->rate));
      auto next = Steady::now();
      for (long long i = 1; !g_interrupted && (a->count == 0 || i <= a->count); ++i) {
        if constexpr (has_header) {
          if (a->stamp) message.header.stamp = wall_time();
        }
        pub.publish(message);
        std::cout << "publishing #" << i << " on " << name << std::endl;
        next += period;
        while (!g_interrupted && Steady::now() < next)
          std::this_thread::sleep_for(
              std::min<Steady::duration>(next - Steady::now(), std::chrono::milliseconds(100)));
      }
      // Reliable readers get the last sample before our participant leaves.
      pub.wait_for_acknowledgments(1.0);
    });
    aploop::require(known,
                    "TYPE '" + a->type + "': unknown message type (known: " + known_types() + ")");
    (void)ctx;
  });
}

void setup_topic(CLI::App& app, aploop::cli::Context& ctx) {
  auto* cmd = app.add_subcommand("topic", "ROS 2 topics over DDS: list, info, echo, hz, pub");
  cmd->require_subcommand(1);
  cmd->footer(
      "Talks to ROS 2 nodes that use rmw_cyclonedds_cpp on the same ROS_DOMAIN_ID, and to\n"
      "other aploop processes. CYCLONEDDS_URI configures Cyclone DDS (interface, peers).\n"
      "Example: aploop topic list -t");
  setup_list(*cmd, ctx);
  setup_info(*cmd, ctx);
  setup_echo(*cmd, ctx);
  setup_hz(*cmd, ctx);
  setup_pub(*cmd, ctx);
}

}  // namespace

APLOOP_COMMAND("topic", setup_topic);

}  // namespace aploop::cli::cmd_topic
