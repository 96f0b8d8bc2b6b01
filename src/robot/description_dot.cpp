#include "aploop/core/file_io.hpp"
#include "aploop/robot/description.hpp"

namespace aploop::robot {

RobotDescription read_robot_description(const std::filesystem::path& file) {
  Problems problems(file.string());
  RobotDescription d = parse_robot_description(read_text_file(file), file, problems);
  problems.throw_if_any();
  return d;
}

std::string description_dot(const RobotDescription& d) {
  auto quoted = [](const std::string& s) { return "\"" + s + "\""; };
  std::string out = "digraph " + quoted(d.name) +
                    " {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n"
                    "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  for (const ComponentSpec& n : d.nodes) {
    // Copies: reading a parameter marks it read, the description stays as is.
    Params p = n.params;
    std::string label = n.name + "\\n" + n.type;
    if (p.has("rate_hz")) label += " @ " + p.text("rate_hz", "") + " Hz";
    if (p.has("device")) label += "\\n[" + p.text("device", "") + "]";
    // An optional stage switched off (epf `enabled: false`) stays in the
    // picture, dashed.
    const bool off = p.has("enabled") && p.text("enabled", "true") == "false";
    if (off) label += "\\n(off: passes frames through)";
    out +=
        "  " + quoted(n.name) + " [label=" + quoted(label) + (off ? ", style=dashed" : "") + "];\n";
  }
  for (const ConnectionSpec& c : d.connections) {
    const auto dot = [](const std::string& s) { return s.find('.'); };
    const std::string from = c.from.substr(0, dot(c.from)), to = c.to.substr(0, dot(c.to));
    const std::string policy = c.policy.kind == EdgePolicy::Kind::kLatest
                                   ? "latest"
                                   : "fifo " + std::to_string(c.policy.capacity);
    out += "  " + quoted(from) + " -> " + quoted(to) + " [label=" +
           quoted(c.from.substr(dot(c.from) + 1) + " -> " + c.to.substr(dot(c.to) + 1) + "\\n" +
                  policy) +
           (c.policy.feedback ? ", style=dashed" : "") + "];\n";
  }
  return out + "}\n";
}

}  // namespace aploop::robot
