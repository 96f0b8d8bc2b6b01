#include "aploop/sec/chain.hpp"

#include <algorithm>
#include <numeric>

#include "aploop/core/error.hpp"
#include "aploop/sec/simulate.hpp"

namespace aploop::sec {

Sec build_sec(const std::vector<Scene>& frames, const std::vector<int>& frame_numbers) {
  require(!frames.empty(), "build_sec: no frames");
  require(frame_numbers.empty() || frame_numbers.size() == frames.size(),
          "build_sec: " + std::to_string(frame_numbers.size()) + " frame numbers for " +
              std::to_string(frames.size()) + " frames");
  Sec sec;
  for (const auto& f : frames) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::find(sec.names.begin(), sec.names.end(), f.name(i)) == sec.names.end())
        sec.names.push_back(f.name(i));
    }
  }
  const std::size_t n = sec.names.size();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    std::vector<int> index(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      if (const auto x = f.find(sec.names[i])) index[i] = static_cast<int>(*x);
    }
    std::vector<Rel> sem(n * n, Rel::kA);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j) {
          sem[i * n + j] = Rel::kN;  // the diagonal holds ids, not relations
        } else if (index[i] >= 0 && index[j] >= 0) {
          sem[i * n + j] = f.rel(index[i], index[j]);
        }
      }
    }
    // A keyframe only where a relation changes (the SEC holds no time).
    if (sec.sems.empty() || sec.sems.back() != sem) {
      sec.sems.push_back(std::move(sem));
      sec.keyframes.push_back(frame_numbers.empty() ? static_cast<int>(k) : frame_numbers[k]);
    }
  }
  return sec;
}

std::vector<SecRow> sec_rows(const Sec& sec) {
  std::vector<SecRow> rows;
  for (std::size_t i = 0; i < sec.objects(); ++i) {
    for (std::size_t j = i + 1; j < sec.objects(); ++j) {
      SecRow r{i, j, {}};
      for (std::size_t k = 0; k < sec.length(); ++k) r.values.push_back(sec.rel(k, i, j));
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

std::vector<SecRow> compressed_rows(const Sec& sec) {
  std::vector<SecRow> out;
  for (auto& r : sec_rows(sec)) {
    if (std::adjacent_find(r.values.begin(), r.values.end(), std::not_equal_to<>()) !=
        r.values.end())
      out.push_back(std::move(r));
  }
  return out;
}

std::vector<std::string> derivative(const SecRow& row) {
  std::vector<std::string> out;
  for (std::size_t k = 1; k < row.values.size(); ++k) {
    if (row.values[k] != row.values[k - 1])
      out.push_back(std::string{to_char(row.values[k - 1]), to_char(row.values[k])});
  }
  return out;
}

std::string row_text(const Sec& sec, const SecRow& row) {
  std::string t = sec.names[row.i] + " - " + sec.names[row.j] + ":";
  for (std::size_t k = 0; k < row.values.size(); ++k) {
    if (k == 0 || row.values[k] != row.values[k - 1])
      t += std::string(" ") + to_char(row.values[k]);
  }
  return t;
}

Sec action_sec(const Scene& scene, const ActionDef& action, const Binding& b) {
  const auto sim = simulate(scene, action, b, true);
  std::vector<Scene> frames;
  int next_id = 0;
  for (const auto& f : sim.frames) {
    for (std::size_t i = 0; i < f.scene.size(); ++i)
      next_id = std::max(next_id, f.scene.object(i).id + 1);
  }
  for (const auto& f : sim.frames) {
    Scene s = f.scene;
    ObjectInfo hand;
    hand.id = next_id;
    hand.name = "hand";
    const auto h = s.add_object(hand);
    for (const auto o : f.hand) s.set_rel(h, o, Rel::kT);
    frames.push_back(std::move(s));
  }
  return build_sec(frames);
}

namespace {

// Best-shift similarity of two sequences in % of the longer one (Aksoy 2011,
// eq. for ξ: slide the shorter along the longer, count equal entries).
template <typename T>
double shift_similarity(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.empty() && b.empty()) return 100.0;
  const auto& s = a.size() <= b.size() ? a : b;
  const auto& l = a.size() <= b.size() ? b : a;
  std::size_t best = 0;
  for (std::size_t shift = 0; shift + s.size() <= l.size(); ++shift) {
    std::size_t eq = 0;
    for (std::size_t k = 0; k < s.size(); ++k) eq += s[k] == l[shift + k] ? 1 : 0;
    best = std::max(best, eq);
  }
  return 100.0 * static_cast<double>(best) / static_cast<double>(l.size());
}

// One-to-one matching of rows maximising the summed similarity: exhaustive
// for small SECs (actions have few changing rows), greedy beyond.
std::vector<int> match_rows(const std::vector<std::vector<double>>& sim, double& total) {
  const std::size_t na = sim.size();
  const std::size_t nb = na ? sim[0].size() : 0;
  std::vector<int> best(na, -1);
  total = 0.0;
  if (na == 0 || nb == 0) return best;
  if (na <= 7 && nb <= 7) {
    std::vector<int> cols(std::max(na, nb));
    std::iota(cols.begin(), cols.end(), 0);
    double best_sum = -1.0;
    do {
      double sum = 0.0;
      for (std::size_t r = 0; r < na; ++r) {
        if (static_cast<std::size_t>(cols[r]) < nb) sum += sim[r][cols[r]];
      }
      if (sum > best_sum) {
        best_sum = sum;
        for (std::size_t r = 0; r < na; ++r)
          best[r] = static_cast<std::size_t>(cols[r]) < nb ? cols[r] : -1;
      }
    } while (std::next_permutation(cols.begin(), cols.end()));
    total = best_sum;
    return best;
  }
  std::vector<char> used(nb, 0);
  for (std::size_t r = 0; r < na; ++r) {
    int arg = -1;
    for (std::size_t c = 0; c < nb; ++c) {
      if (!used[c] && (arg < 0 || sim[r][c] > sim[r][arg])) arg = static_cast<int>(c);
    }
    if (arg >= 0) {
      used[arg] = 1;
      best[r] = arg;
      total += sim[r][arg];
    }
  }
  return best;
}

}  // namespace

SecSimilarity sec_similarity(const Sec& a, const Sec& b) {
  const auto ra = compressed_rows(a);
  const auto rb = compressed_rows(b);
  SecSimilarity out;
  if (ra.empty() && rb.empty()) {
    out.spatial = out.temporal = out.total = 100.0;
    return out;
  }
  std::vector<std::vector<double>> sim(ra.size(), std::vector<double>(rb.size(), 0.0));
  for (std::size_t r = 0; r < ra.size(); ++r) {
    const auto da = derivative(ra[r]);
    for (std::size_t c = 0; c < rb.size(); ++c) sim[r][c] = shift_similarity(da, derivative(rb[c]));
  }
  double total = 0.0;
  const auto match = match_rows(sim, total);
  out.spatial = total / static_cast<double>(std::max(ra.size(), rb.size()));
  // Temporal: columns of the matched rows, keyframe by keyframe.
  std::vector<std::vector<Rel>> ca(a.length()), cb(b.length());
  for (std::size_t r = 0; r < ra.size(); ++r) {
    if (match[r] < 0) continue;
    for (std::size_t k = 0; k < a.length(); ++k) ca[k].push_back(ra[r].values[k]);
    for (std::size_t k = 0; k < b.length(); ++k) cb[k].push_back(rb[match[r]].values[k]);
  }
  double best = 0.0;
  const auto& s = ca.size() <= cb.size() ? ca : cb;
  const auto& l = ca.size() <= cb.size() ? cb : ca;
  for (std::size_t shift = 0; shift + s.size() <= l.size(); ++shift) {
    double sum = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) sum += shift_similarity(s[k], l[shift + k]);
    best = std::max(best, sum / static_cast<double>(l.size()));
  }
  out.temporal = best;
  out.total = 0.5 * (out.spatial + out.temporal);
  return out;
}

}  // namespace aploop::sec
