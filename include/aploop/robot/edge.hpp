#pragma once
// An edge of the node graph: a bounded queue between one output port and one
// input port, with an explicit policy (issue 12): images are latest-only (a
// late consumer wants the newest frame, not a backlog), IMU samples are FIFO
// with a capacity (the EKF needs every sample; when it still falls behind
// the oldest sample is dropped and counted, never memory without bound).

#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "aploop/robot/stamped.hpp"
#include "aploop/robot/wakeup.hpp"

namespace aploop::robot {

struct EdgePolicy {
  enum class Kind {
    kLatest,  ///< One slot: a new message replaces an unread one (counted as a drop).
    kFifo,    ///< Up to `capacity` messages; when full the oldest is dropped and counted.
  };
  Kind kind = Kind::kFifo;
  std::size_t capacity = 16;  ///< Messages held (kFifo; kLatest always holds one).
  /// This edge may close a cycle (a feedback path, e.g. the estimate fed back
  /// to a planner); a cycle of edges without it is refused when the graph is
  /// built, since it can only deadlock or spin.
  bool feedback = false;

  static EdgePolicy latest() { return {Kind::kLatest, 1, false}; }
  static EdgePolicy fifo(std::size_t capacity) { return {Kind::kFifo, capacity, false}; }
  /// "latest" or "fifo"; throws Error otherwise.
  static Kind parse_kind(std::string_view name);
  [[nodiscard]] std::string validate(std::string_view owner = "edge") const;
};

/// Counters of one edge, read while the graph runs.
struct EdgeStats {
  std::size_t pushed = 0;   ///< Messages offered by the producer.
  std::size_t dropped = 0;  ///< Messages lost to the policy (never read).
  std::size_t max_depth = 0;
};

class EdgeQueueBase {
 public:
  EdgeQueueBase(EdgePolicy policy, Wakeup& consumer) : policy_(policy), consumer_(consumer) {}
  virtual ~EdgeQueueBase() = default;
  EdgeQueueBase(const EdgeQueueBase&) = delete;
  EdgeQueueBase& operator=(const EdgeQueueBase&) = delete;

  [[nodiscard]] EdgeStats stats() const {
    std::lock_guard lock(mutex_);
    return stats_;
  }
  [[nodiscard]] const EdgePolicy& policy() const { return policy_; }
  [[nodiscard]] virtual std::size_t size() const = 0;

 protected:
  [[nodiscard]] std::size_t limit() const {
    return policy_.kind == EdgePolicy::Kind::kLatest ? 1 : policy_.capacity;
  }
  EdgePolicy policy_;
  Wakeup& consumer_;
  mutable std::mutex mutex_;
  EdgeStats stats_;
};

template <class T>
class EdgeQueue final : public EdgeQueueBase {
 public:
  using EdgeQueueBase::EdgeQueueBase;

  void push(Stamped<T> message) {
    {
      std::lock_guard lock(mutex_);
      ++stats_.pushed;
      if (items_.size() >= limit()) {
        items_.pop_front();
        ++stats_.dropped;
      }
      items_.push_back(std::move(message));
      if (items_.size() > stats_.max_depth) stats_.max_depth = items_.size();
    }
    consumer_.notify();
  }

// GCC 12 reports the disengaged std::optional<vo::VoMotion> inside a moved
// EvoMeasurement as "used uninitialized" (a false positive of its
// uninitialized-use analysis through optional's move; clang and ASan/UBSan
// see nothing). Silenced for this function only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
  std::optional<Stamped<T>> pop() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) return std::nullopt;
    Stamped<T> front = std::move(items_.front());
    items_.pop_front();
    return front;
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

  [[nodiscard]] std::size_t size() const override {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

 private:
  std::deque<Stamped<T>> items_;
};

}  // namespace aploop::robot
