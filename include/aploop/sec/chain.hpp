#pragma once
// The Semantic Event Chain (spec sec.md "SEM and SEC"): the list of SEMs at
// the keyframes where a touching relation changes, built from one scene per
// camera frame; its compressed and derivative forms; the short row form
// ("apple - hand: N T N"); and the SEC of a simulated action (with the hand
// as an extra row), which is what recognition compares against.

#include <string>
#include <vector>

#include "aploop/sec/binding.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::sec {

struct Sec {
  std::vector<std::string> names;      ///< Objects (rows and columns), in first-seen order.
  std::vector<int> keyframes;          ///< Frame number of each SEM.
  std::vector<std::vector<Rel>> sems;  ///< sems[k][i * n + j].
  [[nodiscard]] std::size_t objects() const { return names.size(); }
  [[nodiscard]] std::size_t length() const { return sems.size(); }
  [[nodiscard]] Rel rel(std::size_t k, std::size_t i, std::size_t j) const {
    return sems[k][i * names.size() + j];
  }
};

/// One row of a SEC: the relation of the pair (i, j), i < j, over keyframes.
struct SecRow {
  std::size_t i = 0, j = 0;
  std::vector<Rel> values;
};

/// Builds the SEC of a frame sequence: objects are matched by name, an object
/// missing from a frame (or absent in it) is A; a new SEM is recorded at every
/// frame where any relation changes. `frame_numbers` defaults to 0, 1, 2, ...
Sec build_sec(const std::vector<Scene>& frames, const std::vector<int>& frame_numbers = {});

/// All rows (pairs i < j) in order.
std::vector<SecRow> sec_rows(const Sec& sec);
/// Compressed form: only the rows that change at least once.
std::vector<SecRow> compressed_rows(const Sec& sec);
/// Derivative form of a row: its transitions in order, e.g. N T N -> {"NT", "TN"}.
std::vector<std::string> derivative(const SecRow& row);
/// Short row form with repeats collapsed: "apple - hand: N T N".
std::string row_text(const Sec& sec, const SecRow& row);

/// The SEC of `action` simulated on `scene`, with a "hand" object added as
/// the last row (hand-only actions: "main - hand: N T N").
Sec action_sec(const Scene& scene, const ActionDef& action, const Binding& b);

/// Similarity of two SECs after Aksoy et al. 2011 ("Learning the semantics
/// of object–action relations by observation", IJRR 30(10)): rows (derivative
/// form) are compared by sliding the shorter over the longer and counting
/// equal transitions (best shift), rows are matched one-to-one to maximise the
/// sum (spatial similarity, normalised by the larger row count, so missing
/// rows count as 0); then, with rows in matched order, keyframe columns of the
/// compressed SECs are compared the same way (temporal similarity). All in %.
struct SecSimilarity {
  double spatial = 0.0;
  double temporal = 0.0;
  double total = 0.0;  ///< Mean of the two.
};
SecSimilarity sec_similarity(const Sec& a, const Sec& b);

}  // namespace aploop::sec
