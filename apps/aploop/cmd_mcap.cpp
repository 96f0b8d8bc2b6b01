// aploop mcap info: what an MCAP recording holds (as `mcap info` prints it),
// after checking the whole file: framing, CRCs, chunk and summary indexes.
// A broken file is named with the byte where it broke (exit 2).
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "aploop/fleet/mcap.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_mcap {
namespace {

std::string seconds(std::uint64_t ns) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f s", static_cast<double>(ns) * 1e-9);
  return buf;
}

void info(const std::string& file) {
  std::uint64_t bytes = 0;
  std::map<std::uint16_t, std::uint64_t> channel_bytes;
  fleet::McapVisitor v;
  v.on_message = [&](const fleet::McapMessage& m) {
    bytes += m.data.size();
    channel_bytes[m.channel_id] += m.data.size();
  };
  const fleet::McapSummary s = fleet::read_mcap(file, v);
  std::map<std::string, int> compressions;
  for (const auto& c : s.compressions) ++compressions[c.empty() ? "none" : c];
  std::map<std::uint16_t, std::string> schema_names;
  for (const auto& sc : s.schemas) schema_names[sc.id] = sc.name + " (" + sc.encoding + ")";

  std::cout << "file:      " << file << " (checked: framing, CRCs, indexes)\n";
  std::cout << "profile:   " << (s.profile.empty() ? "(none)" : s.profile) << "\n";
  std::cout << "library:   " << s.library << "\n";
  std::cout << "messages:  " << s.message_count << " (" << bytes << " bytes of data)\n";
  if (s.message_count > 0) {
    std::cout << "duration:  " << seconds(s.message_end_time - s.message_start_time) << " (from "
              << seconds(s.message_start_time) << ")\n";
  }
  std::cout << "chunks:    " << s.chunk_count;
  for (const auto& [name, n] : compressions) std::cout << "  " << name << ": " << n;
  std::cout << "\nchannels:\n";
  for (const auto& c : s.channels) {
    const auto count =
        s.channel_message_counts.contains(c.id) ? s.channel_message_counts.at(c.id) : 0;
    double hz = 0.0;
    if (count > 1 && s.message_end_time > s.message_start_time) {
      hz = static_cast<double>(count - 1) /
           (static_cast<double>(s.message_end_time - s.message_start_time) * 1e-9);
    }
    char line[512];
    std::snprintf(line, sizeof line, "  (%u) %-28s %8llu msgs %8.2f Hz  %10llu B  : %s [%s]\n",
                  c.id, c.topic.c_str(), static_cast<unsigned long long>(count), hz,
                  static_cast<unsigned long long>(channel_bytes[c.id]),
                  c.schema_id == 0 ? "(no schema)" : schema_names[c.schema_id].c_str(),
                  c.message_encoding.c_str());
    std::cout << line;
  }
}

void setup_mcap(CLI::App& app, Context&) {
  auto* mcap = app.add_subcommand("mcap", "Inspect MCAP recordings (ROS 2, Foxglove)");
  mcap->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto* i = mcap->add_subcommand("info", "Check an MCAP file and list its channels");
  i->add_option("FILE", *file, "MCAP file")->required();
  i->footer("Example:\n  aploop mcap info out/indoor-vo/run.mcap");
  i->callback([file] { info(*file); });
}

}  // namespace

APLOOP_COMMAND("mcap", setup_mcap);

}  // namespace aploop::cli::cmd_mcap
