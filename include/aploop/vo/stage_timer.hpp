#pragma once
// Per-stage wall-clock times of the VO pipeline, one sample per frame, for
// timing.json (median and spread per stage).

#include <map>
#include <string>
#include <vector>

#include "aploop/core/stopwatch.hpp"

namespace aploop::vo {

struct StageStats {
  std::size_t count = 0;
  double median_ms = 0, mean_ms = 0, p10_ms = 0, p90_ms = 0, stddev_ms = 0;
};

class StageTimer {
 public:
  /// Adds one sample [ms] to `stage`.
  void add(const std::string& stage, double ms);
  [[nodiscard]] StageStats stats(const std::string& stage) const;
  [[nodiscard]] std::vector<std::string> stages() const;
  /// The raw samples of `stage` [ms] (empty if none).
  [[nodiscard]] std::vector<double> samples(const std::string& stage) const;
  /// {"stage": {"median_ms": .., "mean_ms": .., ...}, ...}.
  [[nodiscard]] std::string to_json() const;

 private:
  std::map<std::string, std::vector<double>> samples_;
};

/// Measures the time between construction and stop() (or destruction).
class ScopedStage {
 public:
  ScopedStage(StageTimer& timer, std::string stage) : timer_(&timer), stage_(std::move(stage)) {}
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;
  ~ScopedStage() { stop(); }
  /// Records the elapsed time once; returns it [ms].
  double stop();

 private:
  StageTimer* timer_;
  std::string stage_;
  Stopwatch watch_;
  bool stopped_ = false;
  double elapsed_ms_ = 0;
};

}  // namespace aploop::vo
