// The Cyclone DDS transport. One participant per transport; one DDS topic
// per ROS 2 topic ("rt/<name>", created once per participant); writers and
// readers with ROS 2's QoS (reliability, keep-last history, durability;
// a 100 ms max blocking time of reliable writers is our choice) and XCDR1
// data representation, the one ROS 2 uses. Discovery reads the built-in
// DCPSPublication and DCPSSubscription topics, whose readers exist from the
// start so that discover() sees everything announced since.

#include "aploop/fleet/dds_transport.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/fleet/topic_names.hpp"
#include "dds_codec.hpp"
#include "dds_wire.hpp"

namespace aploop::fleet {
namespace {

dds_duration_t to_duration(double seconds) {
  return seconds <= 0 ? 0 : static_cast<dds_duration_t>(seconds * 1e9);
}

// Cyclone's entity handles are > 0; a negative return is an error code.
dds_entity_t checked(dds_entity_t e, const std::string& what) {
  if (e < 0) throw Error(what + ": " + dds_strretcode(e));
  return e;
}

// Owns one Cyclone entity (deleting it deletes its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() {
    if (e_ > 0) dds_delete(e_);
  }
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    std::swap(e_, o.e_);
    return *this;
  }
  [[nodiscard]] dds_entity_t get() const { return e_; }

 private:
  dds_entity_t e_ = 0;
};

class QosHandle {
 public:
  explicit QosHandle(const Qos& q) : q_(dds_create_qos()) {
    dds_qset_reliability(q_,
                         q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                 : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(q.depth));
    dds_qset_durability(q_, q.durability == Durability::kVolatile ? DDS_DURABILITY_VOLATILE
                                                                  : DDS_DURABILITY_TRANSIENT_LOCAL);
    // Cyclone keeps for late joiners what the durability-service history
    // says (default: the last sample only); rmw_cyclonedds_cpp sets it to
    // the history depth, so does this.
    if (q.durability == Durability::kTransientLocal)
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(q.depth),
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q_, 1, &xcdr1);
  }
  ~QosHandle() { dds_delete_qos(q_); }
  QosHandle(const QosHandle&) = delete;
  QosHandle& operator=(const QosHandle&) = delete;
  [[nodiscard]] const dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

const DdsCodec& codec_of(const MessageType& type) {
  const DdsCodec* c = find_dds_codec(*type.cpp);
  // Every type with a Ros2Type specialisation has IDL here; a miss is our bug.
  APLOOP_CHECK(c != nullptr, "no IDL for " + std::string(type.name.ros));
  return *c;
}

class DdsWriter final : public detail::WriterBase {
 public:
  DdsWriter(dds_entity_t participant, dds_entity_t topic, const DdsCodec& codec, const Qos& qos,
            const std::string& name)
      : codec_(codec), name_(name) {
    QosHandle q(qos);
    writer_ = Entity(checked(dds_create_writer(participant, topic, q.get(), nullptr),
                             "dds: cannot create a writer on '" + name + "'"));
  }
  void write(const void* message) override {
    const dds_return_t rc = codec_.write(writer_.get(), message);
    if (rc < 0) throw Error("dds: write on '" + name_ + "' failed: " + dds_strretcode(rc));
  }
  [[nodiscard]] std::size_t matched() const override {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(writer_.get(), &st) < 0) return 0;
    return st.current_count;
  }
  bool wait_for_acknowledgments(double timeout_s) override {
    return dds_wait_for_acks(writer_.get(), to_duration(timeout_s)) == DDS_RETCODE_OK;
  }

 private:
  const DdsCodec& codec_;
  std::string name_;
  Entity writer_;
};

class DdsReader final : public detail::ReaderBase {
 public:
  DdsReader(dds_entity_t participant, dds_entity_t topic, const DdsCodec& codec, const Qos& qos,
            const std::string& name)
      : codec_(codec) {
    QosHandle q(qos);
    reader_ = Entity(checked(dds_create_reader(participant, topic, q.get(), nullptr),
                             "dds: cannot create a reader on '" + name + "'"));
    waitset_ = Entity(checked(dds_create_waitset(participant), "dds: waitset"));
    const dds_entity_t cond =
        checked(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "dds: read condition");
    checked(dds_waitset_attach(waitset_.get(), cond, 0), "dds: waitset attach");
  }

  std::size_t take(std::size_t max, const Sink& sink) override {
    constexpr std::size_t kBatch = 16;
    std::size_t total = 0;
    while (total < max) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const auto want = static_cast<std::uint32_t>(std::min(kBatch, max - total));
      const dds_return_t n = dds_take(reader_.get(), samples, infos, want, want);
      if (n <= 0) break;
      // Deliver after returning the loan would copy twice; the sink copies.
      std::exception_ptr failure;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        try {
          const std::string& from = sender(infos[i].publication_handle);
          codec_.deliver(samples[i], [&](const void* m) { sink(m, from); });
          ++total;
        } catch (...) {
          failure = std::current_exception();
        }
      }
      dds_return_loan(reader_.get(), samples, n);
      if (failure) std::rethrow_exception(failure);
      if (static_cast<std::uint32_t>(n) < want) break;
    }
    return total;
  }

  bool wait(double timeout_s) override {
    dds_attach_t triggered = 0;
    return dds_waitset_wait(waitset_.get(), &triggered, 1, to_duration(timeout_s)) > 0;
  }

  [[nodiscard]] std::size_t matched() const override {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(reader_.get(), &st) < 0) return 0;
    return st.current_count;
  }

  [[nodiscard]] std::vector<std::string> matched_senders() const override {
    std::vector<dds_instance_handle_t> handles(64);
    dds_return_t n = dds_get_matched_publications(reader_.get(), handles.data(), handles.size());
    if (n > static_cast<dds_return_t>(handles.size())) {
      handles.resize(static_cast<std::size_t>(n));
      n = dds_get_matched_publications(reader_.get(), handles.data(), handles.size());
    }
    std::set<std::string> out;
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, handles.size()); ++i)
      if (std::optional<std::string> s = participant_of(handles[i])) out.insert(*s);
    return {out.begin(), out.end()};
  }

 private:
  // "participant <12-byte GUID prefix>" of a matched writer: the sending
  // process, as DDS names it.
  std::optional<std::string> participant_of(dds_instance_handle_t writer) const {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_.get(), writer);
    if (!ep) return std::nullopt;
    static constexpr char kHex[] = "0123456789abcdef";
    std::string name = "participant ";
    for (int i = 0; i < 12; ++i) {
      name += kHex[ep->participant_key.v[i] >> 4];
      name += kHex[ep->participant_key.v[i] & 15];
    }
    dds_builtintopic_free_endpoint(ep);  // frees the struct too
    return name;
  }
  // Cached per writer; discovery may not know the writer yet.
  const std::string& sender(dds_instance_handle_t writer) {
    if (auto it = senders_.find(writer); it != senders_.end()) return it->second;
    if (std::optional<std::string> name = participant_of(writer))
      return senders_.emplace(writer, *name).first->second;
    static const std::string unknown = "an unknown writer";
    return unknown;
  }
  std::map<dds_instance_handle_t, std::string> senders_;
  const DdsCodec& codec_;
  Entity reader_;
  Entity waitset_;
};

class DdsTransport final : public Transport {
 public:
  explicit DdsTransport(const DdsOptions& options)
      : Transport(options.transport),
        domain_(options.domain >= 0 ? options.domain : ros_domain_id_from_environment()) {
    participant_ = Entity(
        checked(dds_create_participant(static_cast<dds_domainid_t>(domain_), nullptr, nullptr),
                "dds: cannot create a participant on domain " + std::to_string(domain_) +
                    " (check CYCLONEDDS_URI and the network interfaces)"));
    publications_ = Entity(checked(
        dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
        "dds: discovery reader"));
    subscriptions_ = Entity(checked(
        dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
        "dds: discovery reader"));
  }

  std::vector<TopicInfo> discover(double wait_s) override {
    detail::wait_until([] { return false; }, wait_s);
    std::map<std::string, TopicInfo> topics;
    std::map<std::string, std::set<std::string>> types;
    const auto collect = [&](dds_entity_t reader, bool publication) {
      constexpr std::uint32_t kMax = 4096;
      std::vector<void*> samples(kMax, nullptr);
      std::vector<dds_sample_info_t> infos(kMax);
      const dds_return_t n =
          dds_read_mask(reader, samples.data(), infos.data(), kMax, kMax,
                        DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        const std::string dds_name = e->topic_name ? e->topic_name : "";
        // Cyclone's own built-in endpoints are not user topics.
        if (dds_name.empty() || dds_name.rfind("DCPS", 0) == 0) continue;
        TopicInfo& t = topics[dds_name];
        t.dds_name = dds_name;
        const std::string ros = ros_topic_from_dds(dds_name);
        t.name = ros.empty() ? dds_name : ros;
        (publication ? t.publishers : t.subscribers)++;
        types[dds_name].insert(ros_type_from_dds(e->type_name ? e->type_name : ""));
      }
      if (n > 0) dds_return_loan(reader, samples.data(), n);
    };
    collect(publications_.get(), true);
    collect(subscriptions_.get(), false);
    std::vector<TopicInfo> out;
    for (auto& [dds_name, t] : topics) {
      t.types.assign(types[dds_name].begin(), types[dds_name].end());
      out.push_back(std::move(t));
    }
    std::sort(out.begin(), out.end(),
              [](const TopicInfo& a, const TopicInfo& b) { return a.name < b.name; });
    return out;
  }

  [[nodiscard]] std::string describe() const override {
    return "dds domain " + std::to_string(domain_);
  }

  // The DDS topic of `name`, created once (Cyclone refuses a second type).
  dds_entity_t topic(const std::string& name, const MessageType& type, const DdsCodec& codec) {
    std::lock_guard lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.first != type.cpp->name())
        throw Error("topic '" + name + "': type " + std::string(type.name.ros) +
                    " requested, but it is in use here with another type");
      return it->second.second.get();
    }
    const std::string dds_name = dds_topic_name(name);
    Entity t(checked(
        dds_create_topic(participant_.get(), codec.descriptor, dds_name.c_str(), nullptr, nullptr),
        "dds: cannot create topic '" + dds_name + "' of type " + std::string(type.name.dds)));
    const dds_entity_t handle = t.get();
    topics_.emplace(name, std::make_pair(std::string(type.cpp->name()), std::move(t)));
    return handle;
  }

  [[nodiscard]] dds_entity_t participant() const { return participant_.get(); }

 protected:
  std::unique_ptr<detail::WriterBase> make_writer(const std::string& name, const MessageType& type,
                                                  const Qos& qos) override {
    const DdsCodec& c = codec_of(type);
    return std::make_unique<DdsWriter>(participant_.get(), topic(name, type, c), c, qos, name);
  }
  std::unique_ptr<detail::ReaderBase> make_reader(const std::string& name, const MessageType& type,
                                                  const Qos& qos) override {
    const DdsCodec& c = codec_of(type);
    return std::make_unique<DdsReader>(participant_.get(), topic(name, type, c), c, qos, name);
  }

 private:
  int domain_;
  // Declared first so it is deleted last (after the readers below).
  Entity participant_;
  Entity publications_;
  Entity subscriptions_;
  std::mutex mutex_;
  std::map<std::string, std::pair<std::string, Entity>> topics_;
};

}  // namespace

int ros_domain_id_from_environment() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (!text || !*text) return 0;
  const std::string s(trim_blanks(text));
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < 0 || v > kMaxRosDomainId)
    throw Error("ROS_DOMAIN_ID = '" + printable(text) + "': must be an integer in [0, " +
                std::to_string(kMaxRosDomainId) + "]");
  return static_cast<int>(v);
}

std::string DdsOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(domain >= -1 && domain <= kMaxRosDomainId, "domain", domain,
          "-1 (ROS_DOMAIN_ID) or in [0, " + std::to_string(kMaxRosDomainId) + "]");
  v.nested(transport.validate(v.child("transport")));
  return v.message();
}

std::unique_ptr<Transport> make_dds_transport(const DdsOptions& options) {
  require_valid(options.validate());
  return std::make_unique<DdsTransport>(options);
}

DdsTypeFacts dds_type_facts(const std::type_info& type) {
  const DdsCodec* c = find_dds_codec(type);
  APLOOP_CHECK(c != nullptr, std::string("no IDL for ") + type.name());
  return {c->descriptor->m_typename, c->descriptor->m_nkeys};
}

std::vector<std::uint8_t> dds_serialized(const MessageType& type, const void* message, int domain) {
  DdsOptions o;
  o.domain = domain;
  DdsTransport t(o);
  const DdsCodec& codec = codec_of(type);
  const dds_entity_t topic = t.topic("/aploop_cdr_probe", type, codec);
  QosHandle q(Qos::defaults());
  Entity reader(
      checked(dds_create_reader(t.participant(), topic, q.get(), nullptr), "dds: probe reader"));
  Entity writer(
      checked(dds_create_writer(t.participant(), topic, q.get(), nullptr), "dds: probe writer"));
  const dds_return_t rc = codec.write(writer.get(), message);
  if (rc < 0) throw Error(std::string("dds: probe write failed: ") + dds_strretcode(rc));
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  const bool got = detail::wait_until(
      [&] { return dds_takecdr(reader.get(), &sd, 1, &info, DDS_ANY_STATE) == 1; }, 1.0);
  if (!got) throw Error("dds: the probe sample did not arrive within 1 s");
  std::vector<std::uint8_t> bytes(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
  ddsi_serdata_unref(sd);
  return bytes;
}

}  // namespace aploop::fleet
