#include "aploop/robot/node.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::robot {

std::string NodeOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("rate_hz", rate_hz);
  v.non_negative("deadline_s", deadline_s);
  v.in_range("realtime_priority", realtime_priority, 0, 99);
  v.in_range("nice", nice, -20, 19);
  v.in_range("cpu", cpu, -1, 1023);
  return v.message();
}

Node::Node(std::string name, NodeOptions options) : name_(std::move(name)), options_(options) {
  require(!name_.empty() && name_.find_first_of(". \t\"") == std::string::npos, [&] {
    return "node name '" + name_ + "': must be non-empty without '.', blanks or quotes";
  });
  require_valid(options_.validate("node " + name_));
}

InputBase* Node::find_input(std::string_view port) const {
  for (const auto& p : inputs_)
    if (p->name() == port) return p.get();
  return nullptr;
}

OutputBase* Node::find_output(std::string_view port) const {
  for (const auto& p : outputs_)
    if (p->name() == port) return p.get();
  return nullptr;
}

void Node::check_new_port(const std::string& port) const {
  APLOOP_CHECK(!port.empty() && find_input(port) == nullptr && find_output(port) == nullptr,
               name_ + "." + port + ": duplicate or empty port name");
}

}  // namespace aploop::robot
