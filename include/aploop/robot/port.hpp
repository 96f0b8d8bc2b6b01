#pragma once
// Typed ports of a node. A port knows its C++ message type, so the graph
// refuses to connect an image output to a pose input when it is built, not
// with a bad cast while flying.

#include <memory>
#include <optional>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "aploop/robot/edge.hpp"

namespace aploop::robot {

class Node;

class PortBase {
 public:
  PortBase(Node& owner, std::string name, const std::type_info& type)
      : owner_(owner), name_(std::move(name)), type_(type) {}
  virtual ~PortBase() = default;
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::type_info& type() const { return type_; }
  [[nodiscard]] Node& owner() const { return owner_; }

 private:
  Node& owner_;
  std::string name_;
  const std::type_info& type_;
};

/// Input side: at most one edge feeds it (a second connect is refused).
class InputBase : public PortBase {
 public:
  using PortBase::PortBase;
  [[nodiscard]] virtual bool connected() const = 0;
  [[nodiscard]] virtual std::size_t queued() const = 0;  ///< Messages waiting.
  /// Creates the edge queue that feeds this input (Graph::connect only).
  virtual EdgeQueueBase& attach(EdgePolicy policy, Wakeup& consumer) = 0;
};

class OutputBase : public PortBase {
 public:
  using PortBase::PortBase;
  /// Adds an edge towards `input` (same message type, checked by the graph).
  virtual void link(EdgeQueueBase& queue) = 0;
};

template <class T>
class Input final : public InputBase {
 public:
  Input(Node& owner, std::string name) : InputBase(owner, std::move(name), typeid(T)) {}

  /// The next message under the edge's policy, or nothing (also when unconnected).
  std::optional<Stamped<T>> take() { return queue_ ? queue_->pop() : std::nullopt; }
  /// Drains the queue and keeps the newest message (for nodes that only want
  /// the current value, such as a controller reading the estimate).
  std::optional<Stamped<T>> take_latest() {
    std::optional<Stamped<T>> last;
    while (auto m = take()) last = std::move(m);
    return last;
  }

  [[nodiscard]] bool connected() const override { return queue_ != nullptr; }
  [[nodiscard]] std::size_t queued() const override { return queue_ ? queue_->size() : 0; }
  EdgeQueueBase& attach(EdgePolicy policy, Wakeup& consumer) override {
    queue_ = std::make_unique<EdgeQueue<T>>(policy, consumer);
    return *queue_;
  }

 private:
  std::unique_ptr<EdgeQueue<T>> queue_;
};

template <class T>
class Output final : public OutputBase {
 public:
  Output(Node& owner, std::string name) : OutputBase(owner, std::move(name), typeid(T)) {}

  /// Sends a copy to every connected input (nothing when unconnected).
  void publish(const Stamped<T>& message) {
    for (EdgeQueue<T>* q : queues_) q->push(message);
  }
  void publish(double stamp, T value) { publish(Stamped<T>{stamp, std::move(value)}); }
  /// True when some input is linked (a costly message can be skipped otherwise).
  [[nodiscard]] bool connected() const { return !queues_.empty(); }

  void link(EdgeQueueBase& queue) override {
    // The graph checked the type before linking, so the cast cannot fail.
    queues_.push_back(&dynamic_cast<EdgeQueue<T>&>(queue));
  }

 private:
  std::vector<EdgeQueue<T>*> queues_;
};

}  // namespace aploop::robot
