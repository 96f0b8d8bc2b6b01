#include "aploop/fleet/topic_names.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"

namespace aploop::fleet {
namespace {

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// One token: [A-Za-z0-9_]+, not starting with a digit.
std::string token_problem(std::string_view token) {
  if (token.empty()) return "must not contain an empty token ('//' or a trailing '/')";
  if (token.front() >= '0' && token.front() <= '9') {
    return "token '" + std::string(token) + "' must not start with a digit";
  }
  for (const char c : token) {
    if (!is_name_char(c))
      return "must contain only [A-Za-z0-9_/], not '" + printable(std::string_view(&c, 1)) + "'";
  }
  return "";
}

}  // namespace

std::string topic_name_problem(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.find("__") != std::string_view::npos) return "must not contain '__'";
  std::string_view rest = name;
  if (rest.front() == '/') rest.remove_prefix(1);
  if (rest.empty()) return "must name a topic, not only '/'";
  while (true) {
    const std::size_t slash = rest.find('/');
    if (std::string problem = token_problem(rest.substr(0, slash)); !problem.empty())
      return problem;
    if (slash == std::string_view::npos) return "";
    rest.remove_prefix(slash + 1);
  }
}

std::string robot_name_problem(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.find("__") != std::string_view::npos) return "must not contain '__'";
  if (name.find('/') != std::string_view::npos) return "must be one token, without '/'";
  return token_problem(name);
}

std::string qualified_topic(std::string_view robot, std::string_view topic) {
  if (std::string problem = topic_name_problem(topic); !problem.empty()) {
    throw Error("topic name '" + printable(topic) + "' " + problem);
  }
  if (topic.front() == '/') return std::string(topic);
  if (std::string problem = robot_name_problem(robot); !problem.empty()) {
    throw Error("robot name '" + printable(robot) + "' " + problem);
  }
  return "/" + std::string(robot) + "/" + std::string(topic);
}

std::string dds_topic_name(std::string_view qualified) {
  APLOOP_CHECK(!qualified.empty() && qualified.front() == '/');
  return "rt" + std::string(qualified);
}

std::string ros_topic_from_dds(std::string_view dds_name) {
  if (dds_name.size() < 4 || dds_name.substr(0, 3) != "rt/") return "";
  return std::string(dds_name.substr(2));
}

}  // namespace aploop::fleet
