#include "aploop/fleet/transport.hpp"

#include <chrono>
#include <thread>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/fleet/topic_names.hpp"

namespace aploop::fleet {

std::string ros_type_from_dds(std::string_view dds_type) {
  // rmw_cyclonedds_cpp: <pkg>::msg::dds_::<Name>_ (also srv/action).
  const std::size_t dds = dds_type.find("::dds_::");
  if (dds == std::string_view::npos || dds_type.size() < dds + 9 || dds_type.back() != '_')
    return std::string(dds_type);
  std::string head(dds_type.substr(0, dds));
  for (std::size_t p = head.find("::"); p != std::string::npos; p = head.find("::"))
    head.replace(p, 2, "/");
  return head + "/" + std::string(dds_type.substr(dds + 8, dds_type.size() - dds - 9));
}

namespace detail {

bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace detail

std::string TransportOptions::validate(std::string_view owner) const {
  Validator v(owner);
  if (!robot.empty()) {
    const std::string problem = robot_name_problem(robot);
    v.check(problem.empty(), "robot", robot, "a ROS 2 name token (" + problem + ")");
  }
  return v.message();
}

Transport::Transport(const TransportOptions& options) : robot_(options.robot) {
  require_valid(options.validate());
}

std::string Transport::resolve(std::string_view topic) const {
  if (robot_.empty() && !topic.empty() && topic.front() != '/') {
    // Root namespace: "/<topic>", validated as such.
    const std::string absolute = "/" + std::string(topic);
    return qualified_topic("", absolute);
  }
  return qualified_topic(robot_, topic);
}

void Transport::check_qos(const std::string& topic, const Qos& qos) {
  if (const std::string m = qos.validate("qos of '" + topic + "'"); !m.empty()) throw Error(m);
}

}  // namespace aploop::fleet
