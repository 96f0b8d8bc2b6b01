// The in-process transport: one bus of topics; a write copies the message
// once into a shared pointer and hands it to every matched reader's history
// (keep-last depth, the oldest replaced), so nothing is serialised. QoS
// matching and transient-local replay follow the DDS rules of qos.hpp, so
// a graph behaves the same before and after it is split over processes.

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/fleet/topic_names.hpp"
#include "aploop/fleet/transport.hpp"

namespace aploop::fleet {
namespace {

struct Bus;

struct ReaderState {
  Qos qos;
  std::deque<std::shared_ptr<const void>> history;
  std::condition_variable_any arrived;
};

struct WriterState {
  Qos qos;
  std::deque<std::shared_ptr<const void>> retained;  // transient-local replay
};

struct TopicState {
  MessageType type;
  std::set<WriterState*> writers;
  std::set<ReaderState*> readers;
};

struct Bus {
  std::mutex mutex;
  std::map<std::string, TopicState> topics;

  // The topic `name`, created with `type`; a second type is refused as a
  // DDS participant refuses a topic re-created with another type.
  TopicState& topic(const std::string& name, const MessageType& type) {
    auto [it, fresh] = topics.try_emplace(name, TopicState{type, {}, {}});
    if (!fresh && *it->second.type.cpp != *type.cpp)
      throw Error("topic '" + name + "': type " + std::string(type.name.ros) +
                  " requested, but it is in use with type " +
                  std::string(it->second.type.name.ros));
    return it->second;
  }
  void forget_if_unused(const std::string& name) {
    auto it = topics.find(name);
    if (it != topics.end() && it->second.writers.empty() && it->second.readers.empty())
      topics.erase(it);
  }
};

void push_keep_last(std::deque<std::shared_ptr<const void>>& h, std::size_t depth,
                    std::shared_ptr<const void> m) {
  if (h.size() >= depth) h.pop_front();
  h.push_back(std::move(m));
}

class InProcessWriter final : public detail::WriterBase {
 public:
  InProcessWriter(std::shared_ptr<Bus> bus, std::string topic, const MessageType& type, Qos qos)
      : bus_(std::move(bus)), topic_(std::move(topic)) {
    state_.qos = qos;
    std::lock_guard lock(bus_->mutex);
    bus_->topic(topic_, type).writers.insert(&state_);
    copy_ = type.copy;
  }
  ~InProcessWriter() override {
    std::lock_guard lock(bus_->mutex);
    bus_->topics.at(topic_).writers.erase(&state_);
    bus_->forget_if_unused(topic_);
  }

  void write(const void* message) override {
    std::shared_ptr<const void> shared = copy_(message);
    std::lock_guard lock(bus_->mutex);
    for (ReaderState* r : bus_->topics.at(topic_).readers) {
      if (!Qos::compatible(state_.qos, r->qos)) continue;
      push_keep_last(r->history, r->qos.depth, shared);
      r->arrived.notify_all();
    }
    if (state_.qos.durability == Durability::kTransientLocal)
      push_keep_last(state_.retained, state_.qos.depth, std::move(shared));
  }

  [[nodiscard]] std::size_t matched() const override {
    std::lock_guard lock(bus_->mutex);
    const auto& readers = bus_->topics.at(topic_).readers;
    return static_cast<std::size_t>(std::count_if(readers.begin(), readers.end(), [&](auto* r) {
      return Qos::compatible(state_.qos, r->qos);
    }));
  }

  // Delivery is synchronous: every matched reader has the sample on return.
  bool wait_for_acknowledgments(double) override { return true; }

 private:
  std::shared_ptr<Bus> bus_;
  std::string topic_;
  WriterState state_;
  std::shared_ptr<const void> (*copy_)(const void*) = nullptr;
};

class InProcessReader final : public detail::ReaderBase {
 public:
  InProcessReader(std::shared_ptr<Bus> bus, std::string topic, const MessageType& type, Qos qos)
      : bus_(std::move(bus)), topic_(std::move(topic)) {
    state_.qos = qos;
    std::lock_guard lock(bus_->mutex);
    TopicState& t = bus_->topic(topic_, type);
    t.readers.insert(&state_);
    // A late-joining transient-local reader gets what such writers kept.
    if (qos.durability == Durability::kTransientLocal) {
      for (WriterState* w : t.writers) {
        if (!Qos::compatible(w->qos, qos)) continue;
        for (const auto& m : w->retained) push_keep_last(state_.history, qos.depth, m);
      }
    }
  }
  ~InProcessReader() override {
    std::lock_guard lock(bus_->mutex);
    bus_->topics.at(topic_).readers.erase(&state_);
    bus_->forget_if_unused(topic_);
  }

  std::size_t take(std::size_t max, const Sink& sink) override {
    std::deque<std::shared_ptr<const void>> batch;
    {
      std::lock_guard lock(bus_->mutex);
      while (!state_.history.empty() && batch.size() < max) {
        batch.push_back(std::move(state_.history.front()));
        state_.history.pop_front();
      }
    }
    static const std::string kSender = "in-process";
    for (const auto& m : batch) sink(m.get(), kSender);
    return batch.size();
  }

  bool wait(double timeout_s) override {
    std::unique_lock lock(bus_->mutex);
    return state_.arrived.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                   [&] { return !state_.history.empty(); });
  }

  [[nodiscard]] std::size_t matched() const override {
    std::lock_guard lock(bus_->mutex);
    const auto& writers = bus_->topics.at(topic_).writers;
    return static_cast<std::size_t>(std::count_if(writers.begin(), writers.end(), [&](auto* w) {
      return Qos::compatible(w->qos, state_.qos);
    }));
  }

  [[nodiscard]] std::vector<std::string> matched_senders() const override {
    if (matched() == 0) return {};
    return {"in-process"};  // one sender: this process
  }

 private:
  std::shared_ptr<Bus> bus_;
  std::string topic_;
  ReaderState state_;
};

class InProcessTransport final : public Transport {
 public:
  explicit InProcessTransport(const TransportOptions& options)
      : Transport(options), bus_(std::make_shared<Bus>()) {}

  std::vector<TopicInfo> discover(double) override {
    std::lock_guard lock(bus_->mutex);
    std::vector<TopicInfo> out;
    for (const auto& [name, t] : bus_->topics) {
      out.push_back({name,
                     dds_topic_name(name),
                     {std::string(t.type.name.ros)},
                     t.writers.size(),
                     t.readers.size()});
    }
    return out;
  }

  [[nodiscard]] std::string describe() const override { return "in-process"; }

 protected:
  std::unique_ptr<detail::WriterBase> make_writer(const std::string& topic, const MessageType& type,
                                                  const Qos& qos) override {
    return std::make_unique<InProcessWriter>(bus_, topic, type, qos);
  }
  std::unique_ptr<detail::ReaderBase> make_reader(const std::string& topic, const MessageType& type,
                                                  const Qos& qos) override {
    return std::make_unique<InProcessReader>(bus_, topic, type, qos);
  }

 private:
  std::shared_ptr<Bus> bus_;
};

}  // namespace

std::unique_ptr<Transport> make_in_process_transport(const TransportOptions& options) {
  return std::make_unique<InProcessTransport>(options);
}

}  // namespace aploop::fleet
