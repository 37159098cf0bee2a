#pragma once
// One DDS participant of the formation, with typed writers and readers on
// the topics of docs/distributed.md. QoS comes from the XML profiles in
// deploy/dds/formation_qos.xml. Every entity is deleted explicitly in the
// destructor (Fast DDS does not do it at process exit).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <atomic>
#include <chrono>
#include <functional>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastcdr/exceptions/Exception.h>

#include "formation/dds/naming.h"
#include "formation/dds/security.h"
#include "formation/dds/writer_owners.h"
#include "formationPubSubTypes.h"

namespace formation::dds {

namespace fdds = eprosima::fastdds::dds;

// The generated type support, made safe against any bytes from the wire:
// fastddsgen's deserialize catches only a short buffer, so a forged sample
// with, say, a boolean byte of 2 or a sequence beyond its bound threw a
// Fast CDR exception through the reader's take into our listener and
// aborted the process (found by tests/fuzz/dds_sample_fuzzer.cpp). Here
// such a sample is one that does not deserialize, and DDS drops it.
template <class PubSubType>
class SafeType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::exception&) {  // std::length_error, std::bad_alloc from a forged length
      return false;
    }
  }
};

// Every topic of the mission, declared once: its name, its type and the QoS
// profiles (deploy/dds/formation_qos.xml) of its writers and readers.
// The UAVs' streams (states, rounds) are one topic each for all UAVs, so a
// participant has a handful of endpoints whatever the formation's size
// (discovery grows with endpoints times participants). A stream writer
// speaks for one UAV, its `owner`; every reader of a stream takes a sample
// only from a writer whose owner is the sample's id (Node, "Who wrote it").
// The formation/* topics are the ground station's.
template <class T, class PubSubType>
struct TopicSpec {
  std::string name;
  const char* writer_profile;
  const char* reader_profile;
  bool uav_stream = false;
  int owner = -1;  // the UAV a stream writer speaks for; -1 for readers and the station's topics
  // "uav/state" or, for one UAV's writer, "uav/state of uav3" (the log's).
  std::string label() const { return owner < 0 ? name : name + " of uav" + std::to_string(owner); }
};
using StateTopic = TopicSpec<msg::UavState, msg::UavStatePubSubType>;
using RoundTopic = TopicSpec<msg::RoundData, msg::RoundDataPubSubType>;
using ThreatTopic = TopicSpec<msg::Threat, msg::ThreatPubSubType>;
using CommandTopic = TopicSpec<msg::Command, msg::CommandPubSubType>;
using ConnectivityTopic = TopicSpec<msg::ConnectivityReport, msg::ConnectivityReportPubSubType>;

// Every UAV's state, each sample naming its recipients (the station reads
// them all; a UAV's readers take only what names it).
// state_topic(k): UAV k's writer of it.
inline StateTopic state_topic(int owner = -1) { return {"uav/state", "stream_writer", "stream_reader", true, owner}; }
// Every UAV's plan and prices of a round, one sample for all the UAVs it is
// for (neighbour-only delivery, docs/distributed.md), each reader filtered
// to what names its UAV (addressed_to). round_topic(k): UAV k's writer.
inline RoundTopic round_topic(int owner = -1) { return {"uav/round", "stream_writer", "stream_reader", true, owner}; }
// The agents' readers of the two streams (profile peer_stream_reader): the
// same topics, read without a liveliness lease or a deadline, which an agent
// does not use and which cost the event thread wake-ups on every sample
// (deploy/dds/formation_qos.xml).
inline StateTopic peer_state_topic() { return {"uav/state", "stream_writer", "peer_stream_reader", true}; }
inline RoundTopic peer_round_topic() { return {"uav/round", "stream_writer", "peer_stream_reader", true}; }
inline ThreatTopic threat_topic() { return {"formation/threats", "latched_writer", "latched_reader"}; }
inline CommandTopic command_topic() { return {"formation/commands", "latched_writer", "latched_reader"}; }
// The ground station's last logged state of every UAV (keyed by id, kept
// for late joiners): a restarted agent (--rejoin) resumes from its own.
inline StateTopic track_topic() { return {"formation/tracks", "latched_writer", "latched_reader"}; }
inline ConnectivityTopic connectivity_topic() { return {"formation/connectivity", "stream_writer", "stream_reader"}; }

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A mission's identity (docs/distributed.md, "Missions on one domain"):
// every sample carries it, and a reader refuses and counts any other.
using MissionId = std::uint64_t;
std::string to_hex(MissionId mission);
// The text as a mission id (1 to 16 hex digits), or nullopt.
std::optional<MissionId> mission_from_hex(const std::string& text);
// The default of a program started without --mission: FNV-1a of the
// scenario file's bytes, so every process of one scenario agrees.
MissionId mission_of_text(const std::string& text);
MissionId mission_of_file(const std::string& path);  // of its bytes (0 bytes if unreadable)
// A program's --mission: the hex text when given, else mission_of_file of
// its scenario; nullopt for text that is not 1 to 16 hex digits.
std::optional<MissionId> mission_option(const std::string& text, const std::string& scenario_path);

// A participant, as the GUID prefix its endpoints share.
using ParticipantKey = eprosima::fastrtps::rtps::GuidPrefix_t;
ParticipantKey participant_of(const fdds::InstanceHandle_t& endpoint);

// The participants of the endpoints matched with one of ours, kept as the
// matched-status callbacks report them (Fast DDS 2.9 has no
// get_matched_subscriptions): who reads a writer, or writes to a reader.
// The callbacks come on DDS threads.
class MatchedParticipants {
 public:
  void update(const fdds::InstanceHandle_t& endpoint, int change) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (change > 0) endpoints_.insert(endpoint);
    else if (change < 0) endpoints_.erase(endpoint);
  }
  std::set<ParticipantKey> participants() const {
    return participants([](const fdds::InstanceHandle_t&) { return true; });
  }
  // Of the endpoints `keep` keeps.
  template <class Keep>
  std::set<ParticipantKey> participants(const Keep& keep) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<ParticipantKey> out;
    for (const auto& e : endpoints_)
      if (keep(e)) out.insert(participant_of(e));
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::set<fdds::InstanceHandle_t> endpoints_;
};

class WriterMatches final : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    matched.update(status.last_subscription_handle, status.current_count_change);
  }
  MatchedParticipants matched;
};

template <class T>
class Writer {
 public:
  Writer(fdds::DataWriter* writer, MissionId mission, const WriterMatches* matches = nullptr)
      : writer_(writer), type_(writer->get_type()), mission_(mission), matches_(matches) {}
  bool write(const T& sample) {
    T stamped = sample;
    stamped.mission(mission_);
    T* data = &stamped;
    if (!writer_->write(data)) return false;
    // The CDR payload this sample puts on the wire (RTPS headers, heartbeats
    // and acknowledgements come on top and are not counted).
    bytes_ += type_->getSerializedSizeProvider(data)();
    return true;
  }
  unsigned long long bytes_written() const { return bytes_; }
  int matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  // The participants whose readers this writer matched.
  std::set<ParticipantKey> reader_participants() const {
    return matches_ ? matches_->matched.participants() : std::set<ParticipantKey>{};
  }

 private:
  fdds::DataWriter* writer_;
  fdds::TypeSupport type_;  // held once: get_type() copies it
  MissionId mission_;
  const WriterMatches* matches_;
  unsigned long long bytes_ = 0;
};

// Calls `on_sample` from the DDS thread for every valid sample of this
// mission taken; another mission's are counted in `foreign` and dropped.
template <class T>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&)>;
  using Size = std::function<std::uint32_t(T&)>;  // the sample's CDR payload [bytes]
  // Whether a writer (its instance handle, its GUID) counts in this
  // reader's liveliness: not one of another mission's participants.
  using Counts = std::function<bool(const fdds::InstanceHandle_t&)>;
  Reader(Callback on_sample, MissionId mission, std::atomic<unsigned long long>* foreign, Size size,
         std::atomic<unsigned long long>* bytes, Counts counts = {})
      : on_sample_(std::move(on_sample)), mission_(mission), foreign_(foreign), size_(std::move(size)), bytes_(bytes),
        counts_(std::move(counts)) {}
  void on_data_available(fdds::DataReader* reader) override {
    if (retired_) return;
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (sample.mission() != mission_) {
        ++*foreign_;
        continue;
      }
      if (owners_ && owners_->owner_of(info.publication_handle) != stream_sender(sample)) {
        ++*misattributed_;
        continue;
      }
      *bytes_ += size_(sample);
      on_sample_(sample);
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    matches_.update(status.last_publication_handle, status.current_count_change);
  }
  // The participants whose writers this reader matched.
  std::set<ParticipantKey> writer_participants() const { return matches_.participants(); }
  // Of a stream: the participants whose writers for UAV `owner` it matched.
  std::set<ParticipantKey> writer_participants(int owner) const {
    if (!owners_) return {};
    return matches_.participants([&](const fdds::InstanceHandle_t& w) { return owners_->owner_of(w) == owner; });
  }
  // A stream's reader takes a sample only from a writer that speaks for the
  // sample's UAV (WriterOwners); the others are counted in `refused`. Set
  // before the DataReader is made.
  void take_only_from_owners(std::shared_ptr<const WriterOwners> owners, std::atomic<unsigned long long>* refused) {
    owners_ = std::move(owners);
    misattributed_ = refused;
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override {
    deadline_misses_ = status.total_count;
  }
  // With `counts`, the alive writers are the ones it counts, followed one
  // by one: another mission's writers on the same topic (a second launch on
  // the domain, yielding) come and go without this mission's writer being
  // judged gone, and a replaced writer's lapse that lands after its
  // successor's match leaves the successor counted. Without, Fast DDS's
  // count of them all.
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    int alive = status.alive_count;
    if (counts_) {
      std::lock_guard<std::mutex> lock(liveliness_mutex_);
      if (status.alive_count_change > 0 && counts_(status.last_publication_handle))
        alive_counted_.insert(status.last_publication_handle);
      else if (status.alive_count_change < 0)
        alive_counted_.erase(status.last_publication_handle);
      alive = static_cast<int>(alive_counted_.size());
    }
    if (owners_) {
      std::lock_guard<std::mutex> lock(liveliness_mutex_);
      const auto& h = status.last_publication_handle;
      if (status.alive_count_change > 0 && (!counts_ || counts_(h))) {
        if (const int owner = owners_->owner_of(h); owner >= 0) {
          OwnerLiveliness& l = by_owner_[owner];
          l.alive.insert(h);
          l.ever = true;
        }
      } else if (status.alive_count_change < 0) {
        for (auto& [owner, l] : by_owner_)
          if (l.alive.erase(h) && l.alive.empty()) l.lapsed_at = std::chrono::steady_clock::now();
      }
    }
    const bool was_alive = alive_writers_ > 0;
    alive_writers_ = alive;
    if (alive > 0) ever_alive_ = true;
    if (alive == 0 && (was_alive || !counts_)) lapsed_at_ = std::chrono::steady_clock::now().time_since_epoch().count();
  }
  int alive_writers() const { return alive_writers_; }
  // Of a stream, lapsed_after for UAV `owner`'s writers alone.
  bool lapsed_after(int owner, std::optional<std::chrono::steady_clock::time_point> last_sample) const {
    std::lock_guard<std::mutex> lock(liveliness_mutex_);
    const auto it = by_owner_.find(owner);
    if (it == by_owner_.end() || !it->second.ever || !it->second.alive.empty()) return false;
    return !last_sample || it->second.lapsed_at >= *last_sample;
  }
  // A writer was alive, none is now, and the count fell to zero after
  // `last_sample` (the last sample this side took from the writer; none:
  // nullopt). A sample taken after the lapse proves a writer alive whatever
  // the count says: liveliness callbacks run on more than one DDS thread
  // (the liveliness protocol's, discovery's when a participant is removed),
  // so a replaced participant's lapse can land after its successor's match.
  bool lapsed_after(std::optional<std::chrono::steady_clock::time_point> last_sample) const {
    if (!ever_alive_ || alive_writers_ != 0) return false;
    return !last_sample || lapsed_at_.load() >= last_sample->time_since_epoch().count();
  }
  // Writers this reader has matched. A writer's own match count does not
  // imply this side's: discovery runs on both sides apart, and a sample that
  // arrives before its reader knows the writer is dropped, left to the
  // reliability protocol to repair.
  int matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  void bind(fdds::DataReader* reader) { reader_ = reader; }
  fdds::DataReader* data_reader() const { return reader_; }
  // Node::replace_reader: no sample reaches the callback any more.
  void retire() { retired_ = true; }
  // A writer was alive once: a count of 0 now means it went silent.
  bool ever_alive() const { return ever_alive_; }
  // Deadline periods (per instance) in which no sample arrived.
  int deadline_misses() const { return deadline_misses_; }

 private:
  fdds::DataReader* reader_ = nullptr;
  Callback on_sample_;
  MissionId mission_;
  std::atomic<unsigned long long>* foreign_;
  Size size_;
  std::atomic<unsigned long long>* bytes_;
  Counts counts_;
  mutable std::mutex liveliness_mutex_;  // liveliness callbacks come on more than one DDS thread
  std::set<fdds::InstanceHandle_t> alive_counted_;
  std::shared_ptr<const WriterOwners> owners_;
  std::atomic<unsigned long long>* misattributed_ = nullptr;
  struct OwnerLiveliness {
    std::set<fdds::InstanceHandle_t> alive;
    bool ever = false;
    std::chrono::steady_clock::time_point lapsed_at;
  };
  std::map<int, OwnerLiveliness> by_owner_;
  std::atomic<int> alive_writers_{0};
  std::atomic<bool> ever_alive_{false};
  std::atomic<std::chrono::steady_clock::rep> lapsed_at_{0};  // steady clock, when the count last fell to 0
  std::atomic<int> deadline_misses_{0};
  std::atomic<bool> retired_{false};
  MatchedParticipants matches_;
};

// The participants whose writers for UAV `owner` both stream readers
// matched (a UAV's state and round writers are on one participant).
template <class A, class B>
std::set<ParticipantKey> writers_of_both(const Reader<A>& a, const Reader<B>& b, int owner) {
  const auto x = a.writer_participants(owner), y = b.writer_participants(owner);
  std::set<ParticipantKey> both;
  for (const auto& p : x)
    if (y.count(p)) both.insert(p);
  return both;
}

// A reader's content filter: a filter class registered by every Node and its
// expression. Fast DDS 2.9.1 evaluates it on arrival: a writer filters for
// no reader it reaches by data sharing, and for the others only with an
// infinite liveliness lease, which the streams' writers do not have
// (docs/distributed.md, "Who sends to whom"). A sample the reader would not take is dropped before it is
// decoded. (Fast DDS's own SQL
// filters need the types' TypeObject code, which Debian's fastddsgen 2.9.1
// generates but its fastcdr headers do not compile against.)
inline constexpr const char* kRecipientsFilter = "FORMATION_RECIPIENTS";
struct ContentFilter {
  std::string filter_class;
  std::string expression;
};

// A state's recipients on the wire (UavState::recipients): ",3,7," for UAVs
// 3 and 7, "*" for everyone (nullopt, or a list too long for the field).
std::string recipients_text(const std::optional<std::set<int>>& to);
// The filter of UAV `id`'s state and round readers: the samples that name it.
ContentFilter addressed_to(int id);
// Of a reader that several UAVs share (the agents one process hosts): the
// samples that name any of them.
ContentFilter addressed_to(const std::set<int>& ids);

// kDefault: Fast DDS's builtin transports (shared memory and data sharing
// between processes of one host, UDP otherwise). kUdp: UDPv4 only, data
// sharing off: every sample crosses the network stack, as between machines
// (deploy/netns.sh hosts, where a packet filter must be able to drop it).
enum class Transport { kDefault, kUdp };

class Node {
 public:
  // Loads the QoS profiles from `qos_file` and joins `domain` as a
  // participant of `mission` (announced in its user data), with DDS
  // Security when `security` is given (security.h; data sharing off then,
  // as every sample must pass the crypto plugin). Topics and types carry
  // `naming`'s names on the wire (naming.h); the code names topics as
  // TopicSpec does either way.
  Node(const std::string& name, const std::string& qos_file, int domain, MissionId mission,
       Transport transport = Transport::kDefault, const std::optional<Credentials>& security = std::nullopt,
       Naming naming = Naming::kFormation);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Profiles that set a deadline get at least this period [s]: a mission
  // with a long control period publishes less often than the XML's default.
  void set_minimum_deadline(double seconds) { minimum_deadline_s_ = seconds; }

  // `owner` >= 0: a stream writer that speaks for UAV `owner` (WriterOwners).
  template <class T, class PubSubType>
  std::unique_ptr<Writer<T>> make_writer(const std::string& topic, const std::string& profile, int owner = -1) {
    std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw DdsError("no data_writer profile " + profile + " in the QoS file");
    raise_deadline(qos.deadline());
    if (transport_ == Transport::kUdp || secure_) qos.data_sharing().off();
    if (owner >= 0) {
      const std::string marker = owner_marker(owner);
      qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(marker.begin(), marker.end()));
    }
    auto matches = std::make_unique<WriterMatches>();
    fdds::DataWriter* w = publisher_for(owner)->create_datawriter(topic_for<PubSubType>(topic), qos, matches.get());
    if (!w) throw DdsError("cannot create a writer on " + topic + (owner >= 0 ? " for uav" + std::to_string(owner) : "") +
                           " with profile " + profile);
    if (owner >= 0) owners_->set(w->guid(), owner);
    writer_listeners_.push_back(std::move(matches));
    return std::make_unique<Writer<T>>(w, mission_, writer_listeners_.back().get());
  }

  MissionId mission() const { return mission_; }
  // Samples of another mission refused by this node's readers.
  unsigned long long foreign_samples() const { return foreign_; }
  // The CDR payload of the samples of this mission its readers took [bytes]
  // (RTPS headers, heartbeats and acknowledgements not counted).
  unsigned long long bytes_received() const { return bytes_received_; }
  // Participants of other formation missions discovered on this domain
  // ("uav3 of mission 0f3a..."), oldest first, whose mission was on the
  // domain before this one (its first participant joined earlier; a tie
  // goes to the smaller id): of two missions launched on one domain, the
  // later one yields. Each announces its mission and when it joined in its
  // user data; under DDS Security only participants that authenticated count.
  std::vector<std::string> older_missions() const;
  // Whether any participant at all was discovered (a discovery server
  // counts): false through a discovery server that never answered.
  bool discovered_anyone() const;
  // Participants of this mission discovered so far (each counted once).
  int mission_participants() const;

  template <class T, class PubSubType>
  std::unique_ptr<Writer<T>> writer(const TopicSpec<T, PubSubType>& topic) {
    if (topic.uav_stream && topic.owner < 0) throw DdsError("a writer of " + topic.name + " must speak for a UAV");
    return make_writer<T, PubSubType>(topic.name, topic.writer_profile, topic.uav_stream ? topic.owner : -1);
  }
  // A stream's reader takes every UAV's samples, each only from a writer
  // that speaks for its UAV.
  template <class T, class PubSubType>
  Reader<T>* reader(const TopicSpec<T, PubSubType>& topic, typename Reader<T>::Callback on_sample,
                    const std::optional<ContentFilter>& filter = std::nullopt) {
    return make_reader<T, PubSubType>(topic.name, topic.reader_profile, std::move(on_sample), filter,
                                      topic.uav_stream);
  }
  // Samples of a stream refused because their writer does not speak for
  // the UAV they name.
  unsigned long long misattributed_samples() const { return misattributed_; }

  // A new reader in place of `old` on its topic, with the same callback
  // (the old one's DataReader is deleted; its listener is kept, retired,
  // as a DDS thread may still be inside it). A transient-local topic
  // delivers the writers' histories to it afresh: the cure for a reader
  // that stopped receiving a writer's samples.
  template <class T, class PubSubType>
  Reader<T>* replace_reader(Reader<T>* old, const TopicSpec<T, PubSubType>& topic,
                            typename Reader<T>::Callback on_sample) {
    std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
    old->retire();
    subscriber_for(topic.uav_stream)->delete_datareader(old->data_reader());
    return reader(topic, std::move(on_sample));
  }

  template <class T, class PubSubType>
  Reader<T>* make_reader(const std::string& topic, const std::string& profile,
                         typename Reader<T>::Callback on_sample,
                         const std::optional<ContentFilter>& filter = std::nullopt, bool uav_stream = false) {
    std::lock_guard<std::recursive_mutex> lock(entities_mutex_);
    auto size = [type = std::make_shared<PubSubType>()](T& sample) { return type->getSerializedSizeProvider(&sample)(); };
    auto listener = std::make_unique<Reader<T>>(std::move(on_sample), mission_, &foreign_, size, &bytes_received_,
                                                [this](const fdds::InstanceHandle_t& writer) {
                                                  return !writer_of_another_mission(writer);
                                                });
    fdds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw DdsError("no data_reader profile " + profile + " in the QoS file");
    raise_deadline(qos.deadline());
    if (transport_ == Transport::kUdp || secure_) qos.data_sharing().off();
    fdds::TopicDescription* description = topic_for<PubSubType>(topic);
    if (filter) description = filtered(topic, *filter);
    if (uav_stream) listener->take_only_from_owners(owners_, &misattributed_);
    fdds::DataReader* r = subscriber_for(uav_stream)->create_datareader(description, qos, listener.get());
    if (!r) throw DdsError("cannot create a reader on " + topic + " with profile " + profile);
    Reader<T>* raw = listener.get();
    raw->bind(r);
    listeners_.push_back(std::move(listener));
    return raw;
  }

 private:
  void raise_deadline(fdds::DeadlineQosPolicy& deadline) const {
    if (minimum_deadline_s_ <= 0 || deadline.period == eprosima::fastrtps::c_TimeInfinite) return;
    if (deadline.period.to_ns() < static_cast<int64_t>(minimum_deadline_s_ * 1e9))
      deadline.period = eprosima::fastrtps::Duration_t(minimum_deadline_s_);
  }

  // The publisher of UAV `owner`'s stream writers: under DDS Security one
  // per UAV, in the partition its marker names; the node's own otherwise.
  fdds::Publisher* publisher_for(int owner);
  // Under DDS Security, the stream readers' subscriber: in every UAV's
  // partition ("uav*"); the node's own otherwise.
  fdds::Subscriber* subscriber_for(bool uav_stream);

  // Whether `writer` belongs to a participant discovered as another
  // mission's (one not discovered yet counts as this mission's).
  bool writer_of_another_mission(const fdds::InstanceHandle_t& writer) const;

  // The topic `name` as seen through `filter` (its topic made first).
  fdds::ContentFilteredTopic* filtered(const std::string& name, const ContentFilter& filter);

  template <class PubSubType>
  fdds::Topic* topic_for(const std::string& name) {
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new SafeType<PubSubType>());
    const std::string type_name = wire_type_name(type.get_type_name(), naming_);
    if (participant_->find_type(type_name).empty() &&
        type.register_type(participant_, type_name) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw DdsError("cannot register type " + type_name);
    const std::string wire_name = wire_topic_name(name, naming_);
    fdds::Topic* topic = participant_->create_topic(wire_name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!topic) throw DdsError("cannot create topic " + wire_name);
    topics_[name] = topic;
    return topic;
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<int, fdds::Publisher*> owner_publishers_;  // under DDS Security, by UAV
  fdds::Subscriber* stream_subscriber_ = nullptr;     // under DDS Security
  std::shared_ptr<WriterOwners> owners_ = std::make_shared<WriterOwners>();
  std::atomic<unsigned long long> misattributed_{0};
  std::map<std::string, fdds::Topic*> topics_;
  // By the topic's name and the filter's expression: the agents a process
  // hosts (uav_agent --ids) read the same topics through their own filters.
  std::map<std::pair<std::string, std::string>, fdds::ContentFilteredTopic*> filtered_;
  // Entities are made by the threads of every agent a process hosts.
  std::recursive_mutex entities_mutex_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::vector<std::unique_ptr<WriterMatches>> writer_listeners_;  // live as long as the writers: the node's
  double minimum_deadline_s_ = 0;
  Transport transport_ = Transport::kDefault;
  Naming naming_ = Naming::kFormation;
  bool secure_ = false;
  MissionId mission_;
  long long joined_ms_;  // system clock when this participant was made [ms since the epoch]
  std::atomic<unsigned long long> foreign_{0};
  std::atomic<unsigned long long> bytes_received_{0};
  class Discovery;
  std::unique_ptr<Discovery> discovery_;
};

// The exit code a program ends with if leaving the DDS domain hangs
// (Node::~Node); 1 until told.
void exit_code_if_leaving_hangs(int code);

// With ROS_DISCOVERY_SERVER set: the error to give up with when `node`
// discovered nobody, not even a server, in kDiscoveryServerPatience_s
// (`waited_s` so far); nullopt otherwise.
constexpr double kDiscoveryServerPatience_s = 10.0;
std::optional<std::string> unreachable_discovery_servers(const Node& node, double waited_s);

}  // namespace formation::dds
