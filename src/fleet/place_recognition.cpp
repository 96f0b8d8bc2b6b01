#include "aploop/fleet/place_recognition.hpp"

#include <algorithm>
#include <limits>
#include <random>

#include "aploop/core/validate.hpp"

namespace aploop::fleet {

std::string MatchOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("max_distance", max_distance, 0, 256).in_range("ratio", ratio, 0.0, 1.0);
  return v.message();
}

std::string PlaceIndexOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.at_least("tables", tables, 1)
      .in_range("bits_per_key", bits_per_key, 1, 32)
      .at_least("max_bucket", max_bucket, 1)
      .at_least("max_candidates", max_candidates, 1)
      .at_least("min_votes", min_votes, 1);
  return v.message();
}

std::vector<FeatureMatch> match_features(const Keyframe& query, const Keyframe& train,
                                         const MatchOptions& options) {
  const std::size_t nq = query.features.size(), nt = train.features.size();
  std::vector<FeatureMatch> out;
  if (nq == 0 || nt == 0) return out;
  // Best from the train side, for the mutual check.
  std::vector<int> best_train_to_query(nt, -1), best_train_distance(nt, 257);
  std::vector<int> best(nq, -1), best_d(nq, 257), second_d(nq, 257);
  for (std::size_t i = 0; i < nq; ++i) {
    const Descriptor& dq = query.features[i].descriptor;
    for (std::size_t j = 0; j < nt; ++j) {
      const int d = hamming(dq, train.features[j].descriptor);
      if (d < best_d[i]) {
        second_d[i] = best_d[i];
        best_d[i] = d;
        best[i] = static_cast<int>(j);
      } else if (d < second_d[i]) {
        second_d[i] = d;
      }
      if (d < best_train_distance[j]) {
        best_train_distance[j] = d;
        best_train_to_query[j] = static_cast<int>(i);
      }
    }
  }
  for (std::size_t i = 0; i < nq; ++i) {
    if (best[i] < 0 || best_d[i] > options.max_distance) continue;
    if (second_d[i] <= 256 && best_d[i] >= options.ratio * second_d[i]) continue;
    if (options.mutual && best_train_to_query[best[i]] != static_cast<int>(i)) continue;
    out.push_back({static_cast<int>(i), best[i], best_d[i]});
  }
  return out;
}

PlaceIndex::PlaceIndex(const PlaceIndexOptions& options) : options_(options) {
  require_valid(options.validate());
  std::mt19937 rng(options.seed);
  std::vector<int> all(256);
  for (int i = 0; i < 256; ++i) all[i] = i;
  for (int t = 0; t < options.tables; ++t) {
    std::shuffle(all.begin(), all.end(), rng);
    bits_.emplace_back(all.begin(), all.begin() + options.bits_per_key);
  }
  tables_.resize(static_cast<std::size_t>(options.tables));
}

std::uint32_t PlaceIndex::key(int table, const Descriptor& d) const {
  std::uint32_t k = 0;
  for (int bit : bits_[static_cast<std::size_t>(table)])
    k = (k << 1) | ((d[static_cast<std::size_t>(bit >> 3)] >> (bit & 7)) & 1u);
  return k;
}

void PlaceIndex::add(std::size_t index, const Keyframe& keyframe) {
  const auto id = static_cast<std::uint32_t>(index);
  for (const KeyframeFeature& f : keyframe.features)
    for (int t = 0; t < options_.tables; ++t) {
      auto& bucket = tables_[static_cast<std::size_t>(t)][key(t, f.descriptor)];
      // One entry per keyframe and bucket: the score counts query features.
      if (bucket.empty() || bucket.back() != id) bucket.push_back(id);
    }
  ++stored_;
}

void PlaceIndex::remove(std::size_t index, const Keyframe& keyframe) {
  const auto id = static_cast<std::uint32_t>(index);
  for (const KeyframeFeature& f : keyframe.features)
    for (int t = 0; t < options_.tables; ++t) {
      auto& table = tables_[static_cast<std::size_t>(t)];
      const auto it = table.find(key(t, f.descriptor));
      if (it == table.end()) continue;
      std::erase(it->second, id);
      if (it->second.empty()) table.erase(it);
    }
  --stored_;
}

std::vector<PlaceCandidate> PlaceIndex::query(
    const Keyframe& query, const std::function<bool(std::size_t)>& allowed) const {
  std::vector<PlaceCandidate> out = ranked(query, allowed);
  if (out.size() > static_cast<std::size_t>(options_.max_candidates))
    out.resize(static_cast<std::size_t>(options_.max_candidates));
  return out;
}

std::vector<PlaceCandidate> PlaceIndex::ranked(
    const Keyframe& query, const std::function<bool(std::size_t)>& allowed) const {
  std::unordered_map<std::uint32_t, int> votes;
  std::vector<std::uint32_t> hits;
  for (const KeyframeFeature& f : query.features) {
    hits.clear();
    for (int t = 0; t < options_.tables; ++t) {
      const auto& table = tables_[static_cast<std::size_t>(t)];
      const auto it = table.find(key(t, f.descriptor));
      if (it == table.end() || it->second.size() > static_cast<std::size_t>(options_.max_bucket))
        continue;
      hits.insert(hits.end(), it->second.begin(), it->second.end());
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (std::uint32_t h : hits) ++votes[h];
  }
  std::vector<PlaceCandidate> out;
  for (const auto& [index, count] : votes)
    if (count >= options_.min_votes && allowed(index)) out.push_back({index, count});
  std::sort(out.begin(), out.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
    return a.votes != b.votes ? a.votes > b.votes : a.keyframe < b.keyframe;
  });
  return out;
}

}  // namespace aploop::fleet
