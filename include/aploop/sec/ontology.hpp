#pragma once
// The action ontology as data (data/sec/ontology.json + data/sec/effects.json):
// the 26 atomic one-hand actions (Wörgötter et al. 2013), the thesis's planning
// rows 27–30 and the project's load/container actions 31–33, each with type,
// goal, structural category, roles, the precondition and postcondition tables
// of the spec (sec.md), the "changes structure" flag, high-level knowledge it
// needs, its movement primitives and its effect definition.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/sec/effect.hpp"

namespace aploop::sec {

/// A cell of the pre/postcondition tables: ✓ (y), ✗ (x), not applicable (n).
enum class Cell : std::uint8_t { kAllowed, kForbidden, kNotApplicable };
/// Cells for the subgraph shapes 1, 2, 3 (docs: structure.hpp).
using ShapeCells = std::array<Cell, 3>;

struct ActionDef {
  int number = 0;  ///< Row number of the spec's tables (1–30), 31–33 project-defined.
  std::string name;
  std::vector<std::string> aliases;
  int type = 1;          ///< 1 hand-only, 2 separation, 3 release-determined.
  std::string goal;      ///< d, r, c, t, h, b (spec "Action ontology").
  std::string category;  ///< Structural category.
  bool has_primary = false;
  bool has_secondary = false;
  ShapeCells pre_main{};                ///< Allowed shapes of the subgraphs around main.
  ShapeCells pre_second{};              ///< Around the second object (secondary, else primary).
  ShapeCells post{};                    ///< Possible shapes around main afterwards.
  bool changes_structure = false;       ///< Only these are expanded by the planner.
  std::string knowledge;                ///< High-level knowledge it needs; empty if none.
  std::vector<std::string> primitives;  ///< Movement primitive templates, "{role}" placeholders.
  std::string example;
  Effect effect;

  /// Whether the second-object columns apply (not all "n").
  [[nodiscard]] bool checks_second() const { return pre_second[0] != Cell::kNotApplicable; }
};

class Ontology {
 public:
  /// Parses and cross-validates both documents; errors name the source and
  /// the action ("effects.json: action 'cut': event 2: unknown role 'knife'").
  static Ontology parse(std::string_view ontology_json, const std::string& ontology_source,
                        std::string_view effects_json, const std::string& effects_source);
  /// Loads <dir>/ontology.json and <dir>/effects.json.
  static Ontology load(const std::filesystem::path& dir);
  /// <data_dir()>/sec (aploop/core/data_dir.hpp: $APLOOP_DATA_DIR, else the
  /// installed share/aploop/data, else the source tree's data/).
  static std::filesystem::path default_dir();
  /// load(default_dir()).
  static const Ontology& builtin();

  [[nodiscard]] const std::vector<ActionDef>& actions() const { return actions_; }
  /// By name or alias; nullptr if unknown.
  [[nodiscard]] const ActionDef* find(std::string_view name) const;
  /// By name or alias; throws Error("unknown action 'x'") listing close names.
  [[nodiscard]] const ActionDef& get(std::string_view name) const;
  /// Index of `a` in actions().
  [[nodiscard]] std::size_t index_of(const ActionDef& a) const {
    return static_cast<std::size_t>(&a - actions_.data());
  }

 private:
  std::vector<ActionDef> actions_;
};

}  // namespace aploop::sec
