#include "aploop/sec/structure.hpp"

namespace aploop::sec {

std::vector<Subgraph> decompose(const Scene& scene, std::size_t center) {
  std::vector<Subgraph> out;
  const int support = scene.support(center);
  out.push_back({center, support, kNone, 1});
  for (std::size_t j = 0; j < scene.size(); ++j) {
    if (j == center || static_cast<int>(j) == support || !scene.touching(center, j)) continue;
    const int shape = scene.support(j) == static_cast<int>(center) ? 3 : 2;
    out.push_back({center, support, static_cast<int>(j), shape});
  }
  return out;
}

ShapeSummary summarize(const Scene& scene, std::size_t center) {
  ShapeSummary s;
  const int support = scene.support(center);
  for (std::size_t j = 0; j < scene.size(); ++j) {
    if (j == center || static_cast<int>(j) == support || !scene.touching(center, j)) continue;
    s.alone = false;
    (scene.support(j) == static_cast<int>(center) ? s.tower : s.neighbour) = true;
  }
  return s;
}

bool shapes_allowed(const ShapeSummary& s, const ShapeCells& c) {
  if (s.alone) return c[0] == Cell::kAllowed;
  return (!s.neighbour || c[1] == Cell::kAllowed) && (!s.tower || c[2] == Cell::kAllowed);
}

const Subgraph* first_forbidden(const std::vector<Subgraph>& subgraphs, const ShapeCells& c) {
  if (subgraphs.size() == 1) return c[0] == Cell::kAllowed ? nullptr : &subgraphs[0];
  for (std::size_t k = 1; k < subgraphs.size(); ++k) {
    if (c[static_cast<std::size_t>(subgraphs[k].shape - 1)] != Cell::kAllowed) return &subgraphs[k];
  }
  return nullptr;
}

std::vector<std::size_t> tower_above(const Scene& scene, std::size_t center) {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < scene.size(); ++j) {
    if (j != center && scene.present(j) && scene.rests_on(j, center)) out.push_back(j);
  }
  return out;
}

}  // namespace aploop::sec
