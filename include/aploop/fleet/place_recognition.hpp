#pragma once
// Place recognition between robots (issue 13): which stored keyframes of
// other robots (or of an earlier session of the same robot) may show the
// place a new keyframe shows, and which of their features correspond.
//
// Candidates. Debian has no bag-of-words vocabulary library (DBoW2/3 and
// fbow are not packaged), and a trained vocabulary would be a data file of
// its own. Instead the index hashes each descriptor with L locality-
// sensitive keys, each the value of B fixed, randomly chosen bits of the
// 256 (bit-sampling LSH for Hamming space, Indyk & Motwani 1998). Two
// descriptors at Hamming distance d share a given key with probability
// (1 - d/256)^B; with B = 16, L = 8 a true correspondence (d ~ 20-40 bits)
// collides in at least one table with probability 0.5-0.9, a random pair
// (d ~ 128) with 8 * 2^-16. A stored keyframe's score is the number of query
// features that collide with at least one of its features; keyframes are
// ranked by that score and only the best few are matched in full.
// Cost per query: L hash lookups per feature plus the bucket lengths
// (buckets holding more than max_bucket entries are skipped as "stop
// words"), so it grows with the number of stored keyframes only through the
// bucket lengths; memory L * 4 bytes per stored feature. Full matching of a
// candidate is brute force, n_query * n_candidate Hamming distances (four
// 64-bit popcounts each).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "aploop/fleet/keyframe.hpp"

namespace aploop::fleet {

struct MatchOptions {
  int max_distance = 64;  ///< Hamming distance above which features never match.
  /// Lowe's ratio test: best < ratio * second best (in the candidate).
  double ratio = 0.85;
  bool mutual = true;  ///< Keep a match only if it is also best from the candidate's side.
  [[nodiscard]] std::string validate(std::string_view owner = "match") const;
};

struct FeatureMatch {
  int query = 0, train = 0;  ///< Feature indices.
  int distance = 0;
};

/// Brute-force descriptor matching of two keyframes' features.
[[nodiscard]] std::vector<FeatureMatch> match_features(const Keyframe& query, const Keyframe& train,
                                                       const MatchOptions& options);

struct PlaceIndexOptions {
  int tables = 8;          ///< L: hash tables.
  int bits_per_key = 16;   ///< B: sampled bits per key (1..32).
  int max_bucket = 2000;   ///< Buckets longer than this are ignored at query time.
  int max_candidates = 3;  ///< Keyframes returned per query, best first.
  int min_votes = 12;      ///< Colliding query features a candidate needs.
  unsigned seed = 7;       ///< Which bits the keys sample (all robots' indexes may differ).
  [[nodiscard]] std::string validate(std::string_view owner = "place") const;
};

struct PlaceCandidate {
  std::size_t keyframe = 0;  ///< The index given to PlaceIndex::add.
  int votes = 0;
};

class PlaceIndex {
 public:
  explicit PlaceIndex(const PlaceIndexOptions& options = {});
  /// Stores the descriptors of `keyframe` under `index` (the caller's handle).
  void add(std::size_t index, const Keyframe& keyframe);
  /// Forgets `index`, which was added with `keyframe` (the same features).
  void remove(std::size_t index, const Keyframe& keyframe);
  /// The best candidates for `query` among stored keyframes for which
  /// `allowed(index)` holds, best first.
  [[nodiscard]] std::vector<PlaceCandidate> query(
      const Keyframe& query, const std::function<bool(std::size_t)>& allowed) const;
  /// Every stored keyframe with at least min_votes for which `allowed`
  /// holds, best first (query() is its first max_candidates): a caller that
  /// knows more about the keyframes, such as whose they are, picks from it.
  [[nodiscard]] std::vector<PlaceCandidate> ranked(
      const Keyframe& query, const std::function<bool(std::size_t)>& allowed) const;
  [[nodiscard]] std::size_t size() const { return stored_; }

 private:
  [[nodiscard]] std::uint32_t key(int table, const Descriptor& d) const;

  PlaceIndexOptions options_;
  std::vector<std::vector<int>> bits_;  ///< Per table: the sampled bit positions.
  std::vector<std::unordered_map<std::uint32_t, std::vector<std::uint32_t>>> tables_;
  std::size_t stored_ = 0;
};

}  // namespace aploop::fleet
