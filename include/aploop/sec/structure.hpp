#pragma once
// Decomposition of the scene graph around one object (spec sec.md "Structure
// around the main object"): subgraphs of the object, its support and at most
// one other touching object. Only three shapes exist:
//   1  the object touches only its support              (a plate on a table)
//   2  it touches another object that rests elsewhere   (a plate next to a cup)
//   3  it touches an object that rests on it, a tower   (an apple on a plate)
// A scene yields one shape-1 subgraph (object + support) and one subgraph per
// touching object other than the support. The precondition tables are read
// so that column 1 applies when the shape-1 subgraph is the only one (the
// object is alone on its support) and columns 2/3 to every further subgraph;
// otherwise a ✗ in column 1 (push apart, stir) could never be satisfied.

#include <cstddef>
#include <vector>

#include "aploop/sec/ontology.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec {

struct Subgraph {
  std::size_t center = 0;
  int support = kNone;  ///< The center's support (kNone for a global support).
  int other = kNone;    ///< The other touching object; kNone for shape 1.
  int shape = 1;        ///< 1, 2 or 3.
};

/// All subgraphs around `center` (shape 1 first, then by the other's index).
std::vector<Subgraph> decompose(const Scene& scene, std::size_t center);

/// Which shapes occur around an object, computed once per scene and object.
struct ShapeSummary {
  bool alone = true;       ///< Only the shape-1 subgraph.
  bool neighbour = false;  ///< At least one shape-2 subgraph.
  bool tower = false;      ///< At least one shape-3 subgraph.
};
ShapeSummary summarize(const Scene& scene, std::size_t center);

/// Whether every subgraph is allowed by `cells` (see the header comment).
bool shapes_allowed(const ShapeSummary& s, const ShapeCells& cells);

/// The first subgraph that `cells` forbids, if any.
const Subgraph* first_forbidden(const std::vector<Subgraph>& subgraphs, const ShapeCells& cells);

/// Every object resting, directly or through others, on `center` (its tower).
std::vector<std::size_t> tower_above(const Scene& scene, std::size_t center);

}  // namespace aploop::sec
