// aploop record / aploop play: ROS 2 recordings in MCAP, as `ros2 bag record
// -s mcap` and `ros2 bag play` do, on the DDS domain of ROS_DOMAIN_ID.
// record subscribes to the named topics (or every ROS 2 topic discovered)
// and writes CDR messages with ros2msg schemas; play checks the whole file
// first (framing, CRCs, every message decodes) and then publishes it with
// the recorded timing.
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/message_types.hpp"
#include "aploop/fleet/ros2_bag.hpp"
#include "aploop/fleet/topic_names.hpp"
#include "command.hpp"
#include "fleet_cli.hpp"

namespace aploop::cli::cmd_record {
namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;

struct RecordArgs {
  std::vector<std::string> topics;
  std::string out;
  double duration = 0.0, discovery = 1.0;
  long long max_messages = 0;
  bool all = false, overwrite = false, quiet = false;
};

// One recorded topic: a type-erased take-and-encode over a typed subscription.
struct Recorded {
  std::string topic, type;
  std::function<std::size_t(fleet::Ros2BagWriter&)> drain;
  std::uint64_t count = 0;
};

Recorded subscribe(fleet::Transport& t, const std::string& topic, const std::string& type) {
  Recorded r{topic, type, {}, 0};
  const bool known = fleet::visit_message_type(type, [&]<class T>() {
    auto sub = std::make_shared<fleet::Subscription<T>>(t.subscribe<T>(topic, listener_qos("")));
    r.type = std::string(fleet::ros2_type_name<T>().ros);
    r.drain = [sub, topic, type = r.type](fleet::Ros2BagWriter& bag) {
      const auto now = fleet::to_nanoseconds(wall_time());
      const auto samples = sub->take();
      for (const T& m : samples) bag.write_cdr(topic, type, fleet::to_cdr(m), now);
      return samples.size();
    };
  });
  if (!known) r.drain = nullptr;
  return r;
}

void record(const RecordArgs& a) {
  require(a.all != !a.topics.empty(), "record: give topics to record, or --all");
  require(a.duration >= 0 && a.max_messages >= 0 && a.discovery >= 0,
          "record: --duration, --max-messages and --discovery must be >= 0");
  for (const std::string& topic : a.topics) {
    if (const std::string p = fleet::topic_name_problem(topic); !p.empty()) {
      throw Error("record: topic '" + topic + "' " + p);
    }
  }
  StagedFiles staged({{}, a.overwrite});
  if (!a.overwrite && fs::exists(a.out)) {
    throw Error("record: " + a.out + " exists (--overwrite replaces it)");
  }
  const fs::path tmp = staged.stage(a.out);
  auto transport = fleet::make_dds_transport({});
  fleet::Ros2BagWriter bag(tmp);
  std::map<std::string, Recorded> recorded;
  std::map<std::string, bool> warned;
  SigintScope sigint;
  const auto start = Steady::now();
  auto last_discovery = Steady::now() - std::chrono::hours(1);
  auto last_report = Steady::now();
  std::uint64_t total = 0;
  if (!a.quiet) std::cerr << "record: " << transport->describe() << ", Ctrl-C stops\n";
  while (!g_interrupted && (a.duration == 0 || seconds_since(start) < a.duration) &&
         (a.max_messages == 0 || total < static_cast<std::uint64_t>(a.max_messages))) {
    // Topics come and go: look again four times a second for new ones (a
    // topic found late loses its first samples).
    if (seconds_since(last_discovery) >= 0.25) {
      last_discovery = Steady::now();
      for (const fleet::TopicInfo& info :
           transport->discover(recorded.empty() ? a.discovery : 0.0)) {
        if (recorded.contains(info.name) || info.types.empty() || info.publishers == 0) continue;
        if (fleet::ros_topic_from_dds(info.dds_name).empty()) continue;  // not a ROS 2 topic
        const bool wanted =
            a.all || std::find(a.topics.begin(), a.topics.end(), info.name) != a.topics.end();
        if (!wanted) continue;
        Recorded r = subscribe(*transport, info.name, info.types[0]);
        if (!r.drain) {
          if (!warned[info.name])
            std::cerr << "record: skipping " << info.name << ": type " << info.types[0]
                      << " is not one aploop knows\n";
          warned[info.name] = true;
          continue;
        }
        if (!a.quiet) std::cerr << "record: subscribed to " << info.name << " [" << r.type << "]\n";
        recorded.emplace(info.name, std::move(r));
      }
    }
    for (auto& [name, r] : recorded) {
      const std::size_t n = r.drain(bag);
      r.count += n;
      total += n;
    }
    if (!a.quiet && seconds_since(last_report) >= 1.0) {
      last_report = Steady::now();
      std::cerr << "record: " << total << " messages on " << recorded.size() << " topics, "
                << static_cast<int>(seconds_since(start)) << " s\r" << std::flush;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  bag.close();
  staged.commit();
  if (!a.quiet) std::cerr << "\n";
  std::cout << "recorded " << total << " messages on " << recorded.size() << " topics to " << a.out
            << "\n";
  for (const auto& [name, r] : recorded)
    std::cout << "  " << name << " [" << r.type << "]: " << r.count << "\n";
  for (const std::string& t : a.topics) {
    if (!recorded.contains(t)) std::cout << "  " << t << ": no publisher seen\n";
  }
}

struct PlayArgs {
  std::string file;
  std::vector<std::string> topics;
  double rate = 1.0, delay = 0.5;
  bool quiet = false;
};

// One topic to replay: publishes a decoded CDR sample.
using Replay = std::function<void(std::span<const std::uint8_t>, const std::string& what)>;

Replay advertise(fleet::Transport& t, const std::string& topic, const std::string& type) {
  Replay replay;
  fleet::visit_message_type(type, [&]<class T>() {
    auto pub = std::make_shared<fleet::Publisher<T>>(t.advertise<T>(topic));
    replay = [pub](std::span<const std::uint8_t> cdr, const std::string& what) {
      pub->publish(fleet::from_cdr<T>(cdr, what));
    };
  });
  return replay;
}

void play(const PlayArgs& a) {
  require(a.rate > 0 && a.rate <= 1000, "play: --rate must be in (0, 1000]");
  require(a.delay >= 0, "play: --delay must be >= 0");
  // First the whole file: a broken one is refused before anything is sent.
  std::map<std::string, std::string> types;
  std::uint64_t selected = 0;
  auto wanted = [&](std::string_view topic) {
    return a.topics.empty() || std::find(a.topics.begin(), a.topics.end(), topic) != a.topics.end();
  };
  const fleet::McapSummary summary =
      fleet::read_ros2_bag(a.file, [&](const fleet::Ros2BagMessage& m) {
        const std::string what =
            a.file + ": " + std::string(m.topic) + " at " + std::to_string(m.log_time_ns) + " ns";
        const bool decodes = fleet::visit_message_type(
            m.ros_type, [&]<class T>() { (void)fleet::from_cdr<T>(m.cdr, what); });
        if (!decodes)
          throw Error(what + ": type " + std::string(m.ros_type) + " is not one aploop knows");
        types[std::string(m.topic)] = std::string(m.ros_type);
        if (wanted(m.topic)) ++selected;
      });
  for (const std::string& t : a.topics) {
    if (!types.contains(t)) throw Error("play: " + a.file + " has no topic " + t);
  }
  auto transport = fleet::make_dds_transport({});
  std::map<std::string, Replay> replay;
  for (const auto& [topic, type] : types) {
    if (wanted(topic)) replay[topic] = advertise(*transport, topic, type);
  }
  if (!a.quiet) {
    std::cerr << "play: " << selected << " messages on " << replay.size() << " topics, "
              << (summary.message_end_time - summary.message_start_time) * 1e-9 / a.rate
              << " s at rate " << a.rate << " on " << transport->describe() << "\n";
  }
  // Readers need a moment to discover the new writers before the first sample.
  std::this_thread::sleep_for(std::chrono::duration<double>(a.delay));
  SigintScope sigint;
  const auto start = Steady::now();
  std::uint64_t sent = 0;
  struct Stop {};
  try {
    fleet::read_ros2_bag(a.file, [&](const fleet::Ros2BagMessage& m) {
      if (g_interrupted) throw Stop{};
      const auto it = replay.find(std::string(m.topic));
      if (it == replay.end()) return;
      const double at =
          static_cast<double>(m.log_time_ns - summary.message_start_time) * 1e-9 / a.rate;
      const double wait = at - seconds_since(start);
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      it->second(m.cdr, a.file);
      ++sent;
    });
  } catch (const Stop&) {
  }
  std::cout << "played " << sent << " of " << selected << " messages from " << a.file
            << (g_interrupted ? " (interrupted)" : "") << "\n";
}

void setup_record(CLI::App& app, Context&) {
  auto r = std::make_shared<RecordArgs>();
  auto* rec = app.add_subcommand("record", "Record ROS 2 topics of the DDS domain to MCAP");
  rec->add_option("TOPICS", r->topics, "Topics to record (fully qualified ROS 2 names)");
  rec->add_flag("--all,-a", r->all, "Record every ROS 2 topic discovered, including later ones");
  rec->add_option("--out,-o", r->out, "MCAP file to write")->required();
  rec->add_option("--duration", r->duration, "Stop after this many seconds (0: at Ctrl-C)");
  rec->add_option("--max-messages", r->max_messages, "Stop after this many messages (0: no limit)");
  rec->add_option("--discovery", r->discovery, "Seconds to wait for the first topics")
      ->capture_default_str();
  rec->add_flag("--overwrite", r->overwrite, "Replace an existing file");
  rec->add_flag("--quiet", r->quiet, "No progress output");
  rec->footer(
      "The domain is ROS_DOMAIN_ID's (0 when unset). Messages are written as ROS 2 CDR with\n"
      "ros2msg schemas (MCAP's ros2 profile): Foxglove, Lichtblick and ros2 bag open the file.\n"
      "The file appears only when the recording ends (Ctrl-C, --duration, --max-messages).\n"
      "Example:\n"
      "  aploop record /flypi/pose /flypi/imu --duration 30 --out run.mcap\n"
      "  aploop mcap info run.mcap && aploop play run.mcap");
  rec->callback([r] { record(*r); });

  auto p = std::make_shared<PlayArgs>();
  auto* pl = app.add_subcommand("play", "Publish an MCAP recording on the DDS domain");
  pl->add_option("FILE", p->file, "MCAP file (ROS 2 profile, CDR messages)")->required();
  pl->add_option("--topics", p->topics, "Only these topics");
  pl->add_option("--rate,-r", p->rate, "Playback speed factor")->capture_default_str();
  pl->add_option("--delay", p->delay, "Seconds to wait for subscribers before the first message")
      ->capture_default_str();
  pl->add_flag("--quiet", p->quiet, "No progress output");
  pl->footer(
      "The whole file is checked first (framing, CRCs, every message decodes); a broken file\n"
      "is refused with the byte where it broke, before anything is published.\n"
      "Example:\n"
      "  aploop play out/indoor-vo/run.mcap --rate 2 --topics /evo/pose /imu");
  pl->callback([p] { play(*p); });
}

}  // namespace

APLOOP_COMMAND("record", setup_record);

}  // namespace aploop::cli::cmd_record
