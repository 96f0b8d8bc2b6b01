#include "aploop/sec/scene.hpp"

#include <cmath>
#include <cstring>
#include <set>

#include "aploop/core/error.hpp"

namespace aploop::sec {

std::size_t Scene::add_object(ObjectInfo info, bool present) {
  const std::size_t n = size();
  std::vector<Rel> rel((n + 1) * (n + 1), Rel::kA);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) rel[i * (n + 1) + j] = rel_[i * n + j];
  }
  rel_ = std::move(rel);
  Slot slot;
  slot.global = info.is_global_support() ? 1 : 0;
  if (objects_.use_count() == 1 && extra_.empty()) {
    objects_->push_back(std::move(info));  // still building: nobody shares the table
  } else {
    extra_.push_back(std::move(info));
  }
  slots_.push_back(slot);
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
  slots_[i].present = present ? 1 : 0;
  for (std::size_t j = 0; j < size(); ++j) {
    if (j == i) continue;
    set_rel(i, j, present && slots_[j].present ? Rel::kN : Rel::kA);
  }
  if (!present) {
    slots_[i].support = kNone;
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
  int s = slots_[above].support;
  for (std::size_t steps = 0; s != kNone && steps <= size(); ++steps) {
    if (static_cast<std::size_t>(s) == below) return true;
    s = slots_[static_cast<std::size_t>(s)].support;
  }
  return false;
}

std::optional<std::size_t> Scene::container_of(std::size_t i) const {
  for (std::size_t j = 0; j < size(); ++j) {
    if (slots_[j].content == static_cast<int>(i)) return j;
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
      // Messages are built only on failure: this loop runs n^2 / 2 times.
      require(rel(i, j) == rel(j, i), [&] {
        return where + ": relation matrix is not symmetric at '" + name(i) + "'-'" + name(j) +
               "' (" + to_char(rel(i, j)) + " vs " + to_char(rel(j, i)) + ")";
      });
      const bool both = present(i) && present(j);
      require(both ? rel(i, j) != Rel::kA : rel(i, j) == Rel::kA, [&] {
        return where + ": relation '" + name(i) + "'-'" + name(j) + "' is " + to_char(rel(i, j)) +
               (both ? " between two present objects" : " but one of them is absent (must be A)");
      });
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
  // Word-wise multiply-xorshift over the symbolic state (the relation matrix
  // dominates: n² bytes, hashed 8 at a time); the planner keys its closed set
  // with it and compares with same_state() on collisions.
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ size();
  auto mix = [&h](std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  };
  auto bytes = [&mix](const void* data, std::size_t len) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t k = 0;
    for (; k + 8 <= len; k += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + k, 8);
      mix(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + k, len - k);
    mix(tail ^ (static_cast<std::uint64_t>(len) << 56));
  };
  bytes(rel_.data(), rel_.size());
  bytes(slots_.data(), slots_.size() * sizeof(Slot));
  return h ^ (h >> 31);
}

bool Scene::same_state(const Scene& o) const { return slots_ == o.slots_ && rel_ == o.rel_; }

}  // namespace aploop::sec
