#include "aploop/vo/stage_timer.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

#include "aploop/core/stats.hpp"

namespace aploop::vo {

void StageTimer::add(const std::string& stage, double ms) { samples_[stage].push_back(ms); }

StageStats StageTimer::stats(const std::string& stage) const {
  StageStats s;
  const auto it = samples_.find(stage);
  if (it == samples_.end() || it->second.empty()) return s;
  const auto& v = it->second;
  s.count = v.size();
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean_ms) * (x - s.mean_ms);
  s.stddev_ms = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  // Linear interpolation between order statistics (type 7, numpy's default).
  s.median_ms = percentile(v, 50);
  s.p10_ms = percentile(v, 10);
  s.p90_ms = percentile(v, 90);
  return s;
}

std::vector<std::string> StageTimer::stages() const {
  std::vector<std::string> names;
  for (const auto& [name, v] : samples_) names.push_back(name);
  return names;
}

std::vector<double> StageTimer::samples(const std::string& stage) const {
  const auto it = samples_.find(stage);
  return it == samples_.end() ? std::vector<double>{} : it->second;
}

std::string StageTimer::to_json() const {
  nlohmann::ordered_json j;
  for (const auto& name : stages()) {
    const auto s = stats(name);
    j[name] = {{"median_ms", s.median_ms}, {"mean_ms", s.mean_ms}, {"stddev_ms", s.stddev_ms},
               {"p10_ms", s.p10_ms},       {"p90_ms", s.p90_ms},   {"frames", s.count}};
  }
  return j.dump(2) + "\n";
}

double ScopedStage::stop() {
  if (!stopped_) {
    elapsed_ms_ = watch_.elapsed_ms();
    timer_->add(stage_, elapsed_ms_);
    stopped_ = true;
  }
  return elapsed_ms_;
}

}  // namespace aploop::vo
