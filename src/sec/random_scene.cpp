#include "aploop/sec/random_scene.hpp"

#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::sec {
namespace {

ObjectInfo make_object(int id, const std::string& name) {
  ObjectInfo o;
  o.id = id;
  o.name = name;
  return o;
}

// Touches pairs of objects resting on the same support with probability p.
void add_contacts(Scene& s, double p, std::mt19937& rng) {
  std::bernoulli_distribution touch(p);
  for (std::size_t i = 1; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.present(i) && s.present(j) && s.support(i) != kNone && s.support(i) == s.support(j) &&
          touch(rng))
        s.set_rel(i, j, Rel::kT);
    }
  }
}

}  // namespace

std::string TabletopOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(objects >= 2, "objects", objects, ">= 2 (the table and one more)");
  v.in_range("stack_probability", stack_probability, 0.0, 1.0);
  v.in_range("contact_probability", contact_probability, 0.0, 1.0);
  v.in_range("content_probability", content_probability, 0.0, 1.0);
  return v.message();
}

Scene random_tabletop(const TabletopOptions& o, std::uint32_t seed) {
  require_valid(o.validate());
  std::mt19937 rng(seed);
  Scene s;
  auto table = make_object(0, "table");
  table.kinds = {std::string(kGlobalSupportKind)};
  s.add_object(table);
  std::bernoulli_distribution stack(o.stack_probability);
  std::bernoulli_distribution hide(o.content_probability);
  for (std::size_t k = 1; k < o.objects; ++k) {
    const std::size_t i = s.add_object(make_object(static_cast<int>(k), "o" + std::to_string(k)));
    std::size_t base = 0;
    if (k > 1 && stack(rng)) {
      std::uniform_int_distribution<std::size_t> pick(1, k - 1);
      base = pick(rng);
      if (!s.present(base)) base = 0;
    }
    s.set_rel(i, base, Rel::kT);
    s.set_support(i, static_cast<int>(base));
  }
  add_contacts(s, o.contact_probability, rng);
  // Contents: hidden objects appended at the end, one per chosen container.
  const std::size_t n = s.size();
  for (std::size_t i = 1; i < n; ++i) {
    if (!hide(rng)) continue;
    const auto c =
        s.add_object(make_object(static_cast<int>(s.size()), "c" + std::to_string(i)), false);
    s.set_content(i, static_cast<int>(c));
  }
  s.validate("random_tabletop(seed " + std::to_string(seed) + ")");
  return s;
}

TowerProblem tower_problem(std::size_t objects, int main_tower, int secondary_tower,
                           std::uint32_t seed, double contact_probability) {
  require(main_tower >= 0 && secondary_tower >= 0, "tower_problem: tower sizes must be >= 0");
  const std::size_t fixed = 3 + static_cast<std::size_t>(main_tower + secondary_tower);
  require(objects >= fixed, "tower_problem: " + std::to_string(objects) +
                                " objects cannot hold the table, main, secondary and towers of " +
                                std::to_string(main_tower) + " + " +
                                std::to_string(secondary_tower));
  std::mt19937 rng(seed);
  Scene s;
  auto table = make_object(0, "table");
  table.kinds = {std::string(kGlobalSupportKind)};
  s.add_object(table);
  // Object ids are shuffled so that the towers are not always the low ids.
  std::vector<int> ids;
  for (std::size_t k = 1; k < objects; ++k) ids.push_back(static_cast<int>(k));
  std::shuffle(ids.begin(), ids.end(), rng);
  std::size_t next = 0;
  auto add = [&](std::size_t on) {
    const int id = ids[next++];
    const auto i = s.add_object(make_object(id, "o" + std::to_string(id)));
    s.set_rel(i, on, Rel::kT);
    s.set_support(i, static_cast<int>(on));
    return i;
  };
  TowerProblem p;
  const auto main = add(0);
  const auto secondary = add(0);
  std::vector<char> reserved(objects, 0);
  reserved[main] = reserved[secondary] = 1;
  std::size_t top = main;
  for (int k = 0; k < main_tower; ++k) reserved[top = add(top)] = 1;
  top = secondary;
  for (int k = 0; k < secondary_tower; ++k) reserved[top = add(top)] = 1;
  std::bernoulli_distribution stack(0.35);
  while (next < ids.size()) {
    std::vector<std::size_t> bases{0};
    for (std::size_t i = 1; i < s.size(); ++i) {
      if (!reserved[i]) bases.push_back(i);
    }
    std::size_t on = 0;
    if (stack(rng))
      on = bases[std::uniform_int_distribution<std::size_t>(0, bases.size() - 1)(rng)];
    add(on);
  }
  add_contacts(s, contact_probability, rng);
  // put on top needs main and secondary apart at the start (its first SEM).
  s.set_rel(main, secondary, Rel::kN);
  s.validate("tower_problem(seed " + std::to_string(seed) + ")");
  p.main = s.name(main);
  p.secondary = s.name(secondary);
  p.actions = main_tower + secondary_tower + 1;
  p.scene = std::move(s);
  return p;
}

}  // namespace aploop::sec
