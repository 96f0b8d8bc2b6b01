#include "aploop/sec/scene.hpp"

#include <cmath>
#include <set>

#include "aploop/core/error.hpp"

namespace aploop::sec {

std::size_t Scene::add_object(ObjectInfo info, bool present) {
  // Copy-on-write: scenes copied by the planner share the object table until
  // one of them grows (a cut piece appears).
  if (objects_.use_count() > 1) objects_ = std::make_shared<std::vector<ObjectInfo>>(*objects_);
  const std::size_t n = size();
  std::vector<Rel> rel((n + 1) * (n + 1), Rel::kA);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) rel[i * (n + 1) + j] = rel_[i * n + j];
  }
  rel_ = std::move(rel);
  objects_->push_back(std::move(info));
  support_.push_back(kNone);
  content_.push_back(kNone);
  present_.push_back(0);
  rel_[n * (n + 1) + n] = Rel::kN;
  if (present) set_present(n, true);
  return n;
}

std::optional<std::size_t> Scene::find(std::string_view name) const {
  for (std::size_t i = 0; i < size(); ++i) {
    if (object(i).name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Scene::find_id(int id) const {
  for (std::size_t i = 0; i < size(); ++i) {
    if (object(i).id == id) return i;
  }
  return std::nullopt;
}

void Scene::set_rel(std::size_t i, std::size_t j, Rel r) {
  rel_[i * size() + j] = r;
  rel_[j * size() + i] = r;
}

void Scene::set_present(std::size_t i, bool present) {
  present_[i] = present ? 1 : 0;
  for (std::size_t j = 0; j < size(); ++j) {
    if (j == i) continue;
    set_rel(i, j, present && present_[j] ? Rel::kN : Rel::kA);
  }
  if (!present) {
    support_[i] = kNone;
    for (auto it = esec_.begin(); it != esec_.end();) {
      it = (it->first.first == i || it->first.second == i) ? esec_.erase(it) : std::next(it);
    }
  }
}

std::vector<std::size_t> Scene::touching_objects(std::size_t i) const {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < size(); ++j) {
    if (j != i && touching(i, j)) out.push_back(j);
  }
  return out;
}

bool Scene::rests_on(std::size_t above, std::size_t below) const {
  // Bounded walk: validate() rules out cycles, the bound keeps a bug from hanging.
  int s = support_[above];
  for (std::size_t steps = 0; s != kNone && steps <= size(); ++steps) {
    if (static_cast<std::size_t>(s) == below) return true;
    s = support_[static_cast<std::size_t>(s)];
  }
  return false;
}

std::optional<std::size_t> Scene::container_of(std::size_t i) const {
  for (std::size_t j = 0; j < size(); ++j) {
    if (content_[j] == static_cast<int>(i)) return j;
  }
  return std::nullopt;
}

const std::vector<Eigen::Vector3d>* Scene::vectors(std::size_t i, std::size_t j) const {
  const auto it = esec_.find({i, j});
  return it == esec_.end() ? nullptr : &it->second;
}

void Scene::set_vectors(std::size_t i, std::size_t j, std::vector<Eigen::Vector3d> v) {
  esec_[{i, j}] = std::move(v);
}

void Scene::validate(const std::string& where) const {
  const std::size_t n = size();
  std::set<int> ids;
  std::set<std::string> names;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& o = object(i);
    require(!o.name.empty(), where + ": object id " + std::to_string(o.id) + " has no name");
    require(ids.insert(o.id).second,
            where + ": object id " + std::to_string(o.id) + " is used twice");
    require(names.insert(o.name).second, where + ": object name '" + o.name + "' is used twice");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string oi = where + ": object '" + name(i) + "'";
    for (std::size_t j = i + 1; j < n; ++j) {
      require(rel(i, j) == rel(j, i), where + ": relation matrix is not symmetric at '" + name(i) +
                                          "'-'" + name(j) + "' (" + to_char(rel(i, j)) + " vs " +
                                          to_char(rel(j, i)) + ")");
      const bool both = present(i) && present(j);
      require(
          both ? rel(i, j) != Rel::kA : rel(i, j) == Rel::kA,
          where + ": relation '" + name(i) + "'-'" + name(j) + "' is " + to_char(rel(i, j)) +
              (both ? " between two present objects" : " but one of them is absent (must be A)"));
    }
    const int s = support(i);
    if (!present(i)) {
      require(s == kNone, oi + " is absent but rests on '" +
                              (s >= 0 && static_cast<std::size_t>(s) < n ? name(s) : "?") + "'");
      require(content(i) == kNone, oi + " is absent but has a content");
      continue;
    }
    if (is_global_support(i)) {
      require(s == kNone, oi + " is a global support and cannot rest on another object");
    } else {
      require(s != kNone, oi + " rests on nothing (every object needs a support; hanging "
                               "structures are out of scope)");
      require(s >= 0 && static_cast<std::size_t>(s) < n, oi + " has an invalid support index");
      require(static_cast<std::size_t>(s) != i, oi + " cannot rest on itself");
      require(touching(i, s), oi + " rests on '" + name(s) + "' but does not touch it");
    }
    const int c = content(i);
    if (c != kNone) {
      require(c >= 0 && static_cast<std::size_t>(c) < n && static_cast<std::size_t>(c) != i,
              oi + " has an invalid content");
      require(!present(c), oi + " contains '" + name(c) + "', which must be absent (hidden)");
    }
  }
  // Support cycles: follow each chain; more steps than objects means a cycle.
  for (std::size_t i = 0; i < n; ++i) {
    int s = support(i);
    std::size_t steps = 0;
    while (s != kNone && steps <= n) {
      s = support(static_cast<std::size_t>(s));
      ++steps;
    }
    require(s == kNone, where + ": support cycle through object '" + name(i) + "'");
  }
  std::set<int> contents;
  for (std::size_t i = 0; i < n; ++i) {
    if (content(i) != kNone)
      require(contents.insert(content(i)).second,
              where + ": object '" + name(content(i)) + "' is the content of two objects");
  }
  for (const auto& [key, vs] : esec_) {
    const auto [i, j] = key;
    const std::string pair = "'" + name(i) + "'-'" + name(j) + "'";
    require(present(i) && present(j),
            where + ": ESEC vectors " + pair + " involve an absent object");
    require(vs.size() <= kMaxEsecVectors, where + ": ESEC vectors " + pair + ": more than " +
                                              std::to_string(kMaxEsecVectors) + " vectors");
    for (const auto& v : vs) {
      require(v.allFinite() && std::abs(v.norm() - 1.0) < 1e-3,
              where + ": ESEC vector of " + pair +
                  " is not of unit length (|v| = " + std::to_string(v.norm()) + ")");
    }
  }
}

std::uint64_t Scene::state_hash() const {
  // FNV-1a over the symbolic state; the planner keys its closed set with it.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  mix(size());
  for (const Rel r : rel_) mix(static_cast<std::uint64_t>(r));
  for (const int s : support_) mix(static_cast<std::uint64_t>(s + 1));
  for (const int c : content_) mix(static_cast<std::uint64_t>(c + 1) << 20);
  for (const auto p : present_) mix(p);
  return h;
}

bool Scene::same_state(const Scene& o) const {
  return rel_ == o.rel_ && support_ == o.support_ && content_ == o.content_ &&
         present_ == o.present_;
}

}  // namespace aploop::sec
