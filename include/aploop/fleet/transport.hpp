#pragma once
// Typed publish/subscribe on ROS 2 topic names: the transport under the robot
// graph (fleet/topic_bridge.hpp). Two implementations share this interface:
// make_in_process_transport() (one process; messages are shared, never
// serialised) and make_dds_transport() (fleet/dds_transport.hpp: Cyclone DDS
// with ROS 2's topic and type names, so ROS 2 tools see the topics). Both
// apply the same QoS rules (fleet/qos.hpp): keep-last history in writers and
// readers and DDS's request/offered matching, so a test run in process
// behaves as the same graph split over machines.
//
// Reading is by polling: take() returns what arrived, oldest first; wait()
// blocks until something arrives. A reader that takes late gets at most its
// history depth of the newest samples, as a DDS reader does.

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "aploop/core/log.hpp"
#include "aploop/fleet/message_checks.hpp"
#include "aploop/fleet/messages.hpp"
#include "aploop/fleet/qos.hpp"

namespace aploop::fleet {

/// A message type without its C++ type: names and a copy function (the
/// in-process transport shares one copy between its readers).
struct MessageType {
  Ros2TypeName name;
  const std::type_info* cpp = nullptr;
  std::shared_ptr<const void> (*copy)(const void* message) = nullptr;

  template <class T>
  static MessageType of() {
    return {ros2_type_name<T>(), &typeid(T), [](const void* m) -> std::shared_ptr<const void> {
              return std::make_shared<const T>(*static_cast<const T*>(m));
            }};
  }
};

/// One topic seen by discovery.
struct TopicInfo {
  std::string name;      ///< ROS 2 name ("/robot1/pose"), or the DDS name of a non-ROS topic.
  std::string dds_name;  ///< "rt/robot1/pose".
  std::vector<std::string> types;  ///< ROS 2 type names, sorted (more than one is a conflict).
  std::size_t publishers = 0;
  std::size_t subscribers = 0;
};

/// The ROS 2 type name of a DDS type name: "geometry_msgs::msg::dds_::Pose_"
/// -> "geometry_msgs/msg/Pose"; other names are returned unchanged.
[[nodiscard]] std::string ros_type_from_dds(std::string_view dds_type);

namespace detail {

class WriterBase {
 public:
  virtual ~WriterBase() = default;
  virtual void write(const void* message) = 0;
  [[nodiscard]] virtual std::size_t matched() const = 0;
  /// True when every matched reliable reader acknowledged every sample.
  virtual bool wait_for_acknowledgments(double timeout_s) = 0;
};

class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  /// Removes up to `max` samples, oldest first, passing each to `sink` (as
  /// a pointer to the reader's message type, with its sender: "participant
  /// <GUID prefix>" over DDS, "in-process" otherwise); returns how many.
  using Sink = std::function<void(const void* message, const std::string& sender)>;
  virtual std::size_t take(std::size_t max, const Sink& sink) = 0;
  /// True when a sample is waiting, after at most `timeout_s`.
  virtual bool wait(double timeout_s) = 0;
  [[nodiscard]] virtual std::size_t matched() const = 0;
  /// The senders (as take() names them) of the writers matched now, sorted,
  /// once each: a process that quit or lost its lease is no longer here.
  [[nodiscard]] virtual std::vector<std::string> matched_senders() const = 0;
};

/// Polls `done` every few milliseconds until it holds or `timeout_s` passed.
bool wait_until(const std::function<bool()>& done, double timeout_s);

}  // namespace detail

template <class T>
class Publisher {
 public:
  Publisher(std::string topic, std::unique_ptr<detail::WriterBase> writer)
      : topic_(std::move(topic)), writer_(std::move(writer)) {}

  void publish(const T& message) { writer_->write(&message); }
  /// Readers matched with this writer (same topic and type, compatible QoS).
  [[nodiscard]] std::size_t matched() const { return writer_->matched(); }
  bool wait_for_matched(std::size_t count, double timeout_s) const {
    return detail::wait_until([&] { return matched() >= count; }, timeout_s);
  }
  /// Reliable writers: true once every matched reader has every sample.
  bool wait_for_acknowledgments(double timeout_s) {
    return writer_->wait_for_acknowledgments(timeout_s);
  }
  /// The fully qualified ROS 2 name.
  [[nodiscard]] const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  std::unique_ptr<detail::WriterBase> writer_;
};

template <class T>
class Subscription {
 public:
  Subscription(std::string topic, std::unique_ptr<detail::ReaderBase> reader)
      : topic_(std::move(topic)), reader_(std::move(reader)) {}

  /// Everything sound that arrived (up to `max` samples), oldest first.
  /// A sample that fails message_problem() (a NaN pose, a broken covariance,
  /// an image shorter than its header says) is dropped and counted; the
  /// first one from each sender is logged (warn) with the sender and why.
  std::vector<T> take(std::size_t max = std::numeric_limits<std::size_t>::max()) {
    std::vector<T> out;
    reader_->take(max, [&](const void* m, const std::string& sender) {
      if (accept(*static_cast<const T*>(m), sender)) out.push_back(*static_cast<const T*>(m));
    });
    return out;
  }
  /// As take(), with who sent each sample (the names of ReaderBase::take).
  std::vector<std::pair<T, std::string>> take_with_senders(
      std::size_t max = std::numeric_limits<std::size_t>::max()) {
    std::vector<std::pair<T, std::string>> out;
    reader_->take(max, [&](const void* m, const std::string& sender) {
      if (accept(*static_cast<const T*>(m), sender))
        out.emplace_back(*static_cast<const T*>(m), sender);
    });
    return out;
  }
  std::optional<T> take_one() {
    std::optional<T> out;
    while (!out) {
      bool any = false;
      reader_->take(1, [&](const void* m, const std::string& sender) {
        any = true;
        if (accept(*static_cast<const T*>(m), sender)) out = *static_cast<const T*>(m);
      });
      if (!any) break;
    }
    return out;
  }
  /// Samples dropped because they failed message_problem().
  [[nodiscard]] std::size_t dropped() const { return dropped_; }
  /// True when a sample is waiting, after at most `timeout_s`.
  bool wait(double timeout_s) { return reader_->wait(timeout_s); }
  [[nodiscard]] std::size_t matched() const { return reader_->matched(); }
  /// Who the matched writers are ("participant <GUID prefix>" over DDS),
  /// to tell a restarted sender from a second live one.
  [[nodiscard]] std::vector<std::string> matched_senders() const {
    return reader_->matched_senders();
  }
  bool wait_for_matched(std::size_t count, double timeout_s) const {
    return detail::wait_until([&] { return matched() >= count; }, timeout_s);
  }
  [[nodiscard]] const std::string& topic() const { return topic_; }

 private:
  bool accept(const T& m, const std::string& sender) {
    const std::string problem = message_problem(m);
    if (problem.empty()) return true;
    ++dropped_;
    if (warned_.insert(sender).second) {
      APLOOP_LOG(warn, "fleet: " + topic_ + ": dropped a sample from " + sender + ": " + problem +
                           " (further bad samples from it are dropped and counted, not logged)");
    }
    return false;
  }
  std::string topic_;
  std::unique_ptr<detail::ReaderBase> reader_;
  std::size_t dropped_ = 0;
  std::set<std::string> warned_;
};

struct TransportOptions {
  /// Namespace of relative topic names ("pose" -> "/<robot>/pose"); "" puts
  /// them in the root namespace ("/pose") as a ROS 2 node without one does.
  std::string robot;
  [[nodiscard]] std::string validate(std::string_view owner = "transport") const;
};

class Transport {
 public:
  virtual ~Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// A writer on `topic` (ROS 2 name, relative or absolute). Throws Error on
  /// an invalid name or QoS, or a topic already used here with another type.
  template <class T>
  Publisher<T> advertise(std::string_view topic, const Qos& qos = Qos::defaults()) {
    std::string name = resolve(topic);
    check_qos(name, qos);
    auto writer = make_writer(name, MessageType::of<T>(), qos);
    return Publisher<T>(std::move(name), std::move(writer));
  }

  /// A reader on `topic`; as advertise().
  template <class T>
  Subscription<T> subscribe(std::string_view topic, const Qos& qos = Qos::defaults()) {
    std::string name = resolve(topic);
    check_qos(name, qos);
    auto reader = make_reader(name, MessageType::of<T>(), qos);
    return Subscription<T>(std::move(name), std::move(reader));
  }

  /// The fully qualified ROS 2 name of `topic` here; throws Error naming the
  /// problem when it is not a valid ROS 2 name.
  [[nodiscard]] std::string resolve(std::string_view topic) const;

  /// Topics with their types and endpoint counts, after waiting up to
  /// `wait_s` for discovery (the in-process transport knows at once).
  virtual std::vector<TopicInfo> discover(double wait_s) = 0;

  /// "in-process" or "dds domain 7".
  [[nodiscard]] virtual std::string describe() const = 0;

 protected:
  explicit Transport(const TransportOptions& options);
  virtual std::unique_ptr<detail::WriterBase> make_writer(const std::string& topic,
                                                          const MessageType& type,
                                                          const Qos& qos) = 0;
  virtual std::unique_ptr<detail::ReaderBase> make_reader(const std::string& topic,
                                                          const MessageType& type,
                                                          const Qos& qos) = 0;

 private:
  static void check_qos(const std::string& topic, const Qos& qos);
  std::string robot_;
};

/// A transport inside one process: every publisher and subscription made
/// from the returned object share one bus (the process's in-process edges).
[[nodiscard]] std::unique_ptr<Transport> make_in_process_transport(
    const TransportOptions& options = {});

}  // namespace aploop::fleet
