#include "aploop/sec/dot.hpp"

#include <sstream>

namespace aploop::sec {
namespace {
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string scene_to_dot(const Scene& scene, const std::string& title) {
  std::ostringstream out;
  out << "graph scene {\n  graph [rankdir=BT, fontname=\"Helvetica\"";
  if (!title.empty()) out << ", label=" << quoted(title) << ", labelloc=t";
  out << "];\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n";
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const auto& o = scene.object(i);
    out << "  n" << o.id << " [label=" << quoted(std::to_string(o.id) + ": " + o.name);
    if (!scene.present(i)) {
      out << ", style=\"rounded,dashed\", fontcolor=gray50, color=gray50";
    } else if (scene.is_global_support(i)) {
      out << ", style=\"rounded,filled\", fillcolor=gray90";
    }
    out << "];\n";
  }
  for (std::size_t i = 0; i < scene.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.size(); ++j) {
      if (!scene.touching(i, j)) continue;
      const auto a = scene.object(i).id;
      const auto b = scene.object(j).id;
      if (scene.support(i) == static_cast<int>(j)) {
        out << "  n" << a << " -- n" << b << " [dir=forward, penwidth=2, label=\"on\"];\n";
      } else if (scene.support(j) == static_cast<int>(i)) {
        out << "  n" << b << " -- n" << a << " [dir=forward, penwidth=2, label=\"on\"];\n";
      } else {
        out << "  n" << a << " -- n" << b << " [label=\"T\"];\n";
      }
    }
    if (scene.content(i) != kNone) {
      out << "  n" << scene.object(scene.content(i)).id << " -- n" << scene.object(i).id
          << " [style=dotted, dir=forward, label=\"inside\"];\n";
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace aploop::sec
