#pragma once
// Graphviz DOT export of a scene graph: objects are nodes, touching relations
// are undirected edges, the support relation is drawn as a bold arrow from an
// object down to what it rests on; absent objects are dashed, grey nodes.

#include <string>

#include "aploop/sec/scene.hpp"

namespace aploop::sec {

/// A complete "graph { ... }" document; `title` becomes the graph label.
std::string scene_to_dot(const Scene& scene, const std::string& title = "");

}  // namespace aploop::sec
