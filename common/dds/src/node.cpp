#include "formation/dds/node.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <set>

namespace formation::dds {

using eprosima::fastrtps::types::ReturnCode_t;

namespace {
constexpr char kUserDataPrefix[] = "formation-mission:";
}

std::string to_hex(MissionId mission) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(mission));
  return text;
}

std::optional<MissionId> mission_from_hex(const std::string& text) {
  if (text.empty() || text.size() > 16) return std::nullopt;
  MissionId value = 0;
  for (char c : text) {
    const int digit = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (c >= 'a' && c <= 'f')                   ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F')                   ? c - 'A' + 10
                                                                 : -1;
    if (digit < 0) return std::nullopt;
    value = value << 4 | static_cast<MissionId>(digit);
  }
  return value;
}

MissionId mission_of_text(const std::string& text) {
  MissionId h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

MissionId mission_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return mission_of_text(text.str());
}

std::optional<MissionId> mission_option(const std::string& text, const std::string& scenario_path) {
  return text.empty() ? std::optional<MissionId>(mission_of_file(scenario_path)) : mission_from_hex(text);
}

// A participant's user data: "formation-mission:<hex>@<ms>", its mission
// and when it joined (system clock, ms since the epoch). Without "@" (an
// older build) it counts as having joined last.
struct Announcement {
  std::string mission;
  long long joined_ms = std::numeric_limits<long long>::max();
};
std::optional<Announcement> parse_announcement(const std::string& data) {
  if (data.rfind(kUserDataPrefix, 0) != 0) return std::nullopt;  // not a formation process
  Announcement a;
  const std::string rest = data.substr(sizeof kUserDataPrefix - 1);
  const size_t at = rest.find('@');
  a.mission = rest.substr(0, at);
  if (at != std::string::npos) {
    try {
      a.joined_ms = std::stoll(rest.substr(at + 1));
    } catch (const std::exception&) {
    }
  }
  return a;
}

// Remembers the participants of other missions as they are discovered
// (called from a DDS thread). Under DDS Security only those that
// authenticated count: anyone can announce anything in clear.
class Node::Discovery : public fdds::DomainParticipantListener {
 public:
  Discovery(MissionId mission, long long joined_ms, bool secure, std::shared_ptr<WriterOwners> owners)
      : ours_(to_hex(mission)), secure_(secure), ours_joined_ms_(joined_ms), owners_(std::move(owners)) {}
  // Who wrote it (WriterOwners): reported before the writer is matched with
  // any of this participant's readers. Under DDS Security the owner is the
  // writer's one partition, which its permissions had to grant; the user
  // data, which anyone can set, is not looked at.
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status != Status::DISCOVERED_WRITER && info.status != Status::CHANGED_QOS_WRITER) return;
    int owner = -1;
    if (secure_) {
      const auto& partitions = info.info.m_qos.m_partition;
      if (partitions.size() == 1) owner = owner_from_marker(partitions.names().front());
    } else {
      const auto& bytes = info.info.m_qos.m_userData.data_vec();
      owner = owner_from_marker(std::string(bytes.begin(), bytes.end()));
    }
    owners_->set(info.info.guid(), owner);
  }
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    anyone_ = true;
    const auto& bytes = info.info.m_userData.data_vec();
    const auto a = parse_announcement(std::string(bytes.begin(), bytes.end()));
    if (!a) return;
    std::ostringstream guid;
    guid << info.info.m_guid;
    std::lock_guard<std::mutex> lock(mutex_);
    if (a->mission == ours_) {
      if (ours_seen_.insert(guid.str()).second) ours_joined_ms_ = std::min(ours_joined_ms_, a->joined_ms);
      return;
    }
    if (std::none_of(others_.begin(), others_.end(), [&](const Other& o) { return o.guid == guid.str(); }))
      others_.push_back({guid.str(), std::string(info.info.m_participantName.c_str()) + " of mission " + a->mission,
                         a->mission, a->joined_ms});
  }
#if HAVE_SECURITY
  // With DDS Security: a participant that failed authentication (no
  // identity of the keystore's CA, or a handshake that did not complete).
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid;
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      spdlog::debug("DDS Security: participant {} authenticated", guid.str());
      authenticated_.insert(guid.str());
      return;
    }
    // Said once per participant (Fast DDS repeats it at every announcement).
    if (refused_.insert(guid.str()).second)
      spdlog::warn("DDS Security: participant {} failed authentication: nothing is exchanged with it", guid.str());
  }
#endif
  bool anyone() const { return anyone_; }
  // `participant` (a GUID as printed) was discovered as another mission's.
  bool of_another_mission(const std::string& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::any_of(others_.begin(), others_.end(), [&](const Other& o) { return o.guid == participant; });
  }
  int ours_seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(ours_seen_.size());
  }
  // Participants that count of missions that were on the domain before
  // this one (its earliest participant joined earlier; a tie goes to the
  // smaller mission id), oldest first.
  std::vector<std::string> older() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, long long> first_joined;  // by mission
    for (const Other& o : others_)
      if (counts(o)) {
        auto [it, fresh] = first_joined.emplace(o.mission, o.joined_ms);
        if (!fresh) it->second = std::min(it->second, o.joined_ms);
      }
    std::vector<std::string> out;
    for (const Other& o : others_) {
      if (!counts(o)) continue;
      const long long theirs = first_joined.at(o.mission);
      if (theirs < ours_joined_ms_ || (theirs == ours_joined_ms_ && o.mission < ours_))
        out.push_back(o.who);
    }
    return out;
  }

 private:
  struct Other {
    std::string guid, who, mission;
    long long joined_ms;
  };
  bool counts(const Other& o) const { return !secure_ || authenticated_.count(o.guid) > 0; }

  const std::string ours_;
  const bool secure_;
  mutable std::mutex mutex_;
  long long ours_joined_ms_;  // the earliest of this mission's participants seen
  std::vector<Other> others_;
  std::set<std::string> refused_, authenticated_;
  std::set<std::string> ours_seen_;
  std::atomic<bool> anyone_{false};
  std::shared_ptr<WriterOwners> owners_;
};

fdds::Publisher* Node::publisher_for(int owner) {
  if (owner < 0 || !secure_) return publisher_;
  auto it = owner_publishers_.find(owner);
  if (it != owner_publishers_.end()) return it->second;
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  qos.partition().push_back(owner_marker(owner).c_str());
  fdds::Publisher* p = participant_->create_publisher(qos);
  if (!p) throw DdsError("cannot create the publisher of uav" + std::to_string(owner) + "'s streams");
  owner_publishers_[owner] = p;
  return p;
}

fdds::Subscriber* Node::subscriber_for(bool uav_stream) {
  if (!uav_stream || !secure_) return subscriber_;
  if (!stream_subscriber_) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back("uav*");
    stream_subscriber_ = participant_->create_subscriber(qos);
    if (!stream_subscriber_) throw DdsError("cannot create the subscriber of the UAVs' streams");
  }
  return stream_subscriber_;
}

std::vector<std::string> Node::older_missions() const { return discovery_->older(); }

bool Node::writer_of_another_mission(const fdds::InstanceHandle_t& writer) const {
  eprosima::fastrtps::rtps::GUID_t participant = eprosima::fastrtps::rtps::iHandle2GUID(writer);
  participant.entityId = eprosima::fastrtps::rtps::c_EntityId_RTPSParticipant;
  std::ostringstream guid;
  guid << participant;
  return discovery_->of_another_mission(guid.str());
}
bool Node::discovered_anyone() const { return discovery_->anyone(); }
int Node::mission_participants() const { return discovery_->ours_seen(); }

std::optional<std::string> unreachable_discovery_servers(const Node& node, double waited_s) {
  const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
  if (!servers || !*servers || waited_s < kDiscoveryServerPatience_s || node.discovered_anyone()) return std::nullopt;
  return "no discovery server answered within " + std::to_string(static_cast<int>(kDiscoveryServerPatience_s)) +
         " s at ROS_DISCOVERY_SERVER=" + servers + " (is the server running, and its address reachable from here?)";
}

namespace {

// Fast DDS's filter interfaces have no virtual destructor; the filters are
// deleted as what they are (RecipientsFilter), never through the interface.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
// The recipients filter (addressed_to): takes a state or round that names the reader's
// UAV, or "*". Fast DDS 2.9.1 runs it on arrival, before the sample is
// taken (a writer would run it for the readers that announced it only with
// an infinite liveliness lease, and not for readers it reaches by data
// sharing: docs/distributed.md, "Who sends to whom"). A sample that does not
// deserialize passes: the reader's own checks refuse it and count it.
// A round (RoundData) carries its recipients right after its mission and
// key: only that prefix is read, not the plan and the prices.
class RecipientsFilter final : public fdds::IContentFilter {
 public:
  // `ids`: one id, or several separated by commas (the agents one process
  // hosts share a reader: a sample naming any of them passes).
  RecipientsFilter(const fdds::TopicDataType* type, const std::string& ids, bool round) : type_(type), round_(round) {
    for (size_t at = 0; at <= ids.size();) {
      const size_t comma = std::min(ids.find(',', at), ids.size());
      needles_.push_back(std::string(",").append(ids, at, comma - at).append(","));
      at = comma + 1;
    }
  }
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    std::string recipients;
    try {
      if (round_) {
        eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
        eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
        cdr.read_encapsulation();
        std::uint64_t mission = 0;
        std::int32_t id = 0;
        cdr >> mission >> id >> recipients;
      } else {
        msg::UavState state;
        // Deserializing reads the payload and leaves it as it was; the
        // interface hands it over const.
        if (!const_cast<fdds::TopicDataType*>(type_)->deserialize(const_cast<SerializedPayload*>(&payload), &state))
          return true;
        recipients = state.recipients().to_string();
      }
    } catch (const std::exception&) {
      return true;
    }
    if (recipients == "*") return true;
    for (const auto& needle : needles_)
      if (recipients.find(needle) != std::string::npos) return true;
    return false;
  }

 private:
  const fdds::TopicDataType* type_;
  std::vector<std::string> needles_;
  bool round_;
};

class RecipientsFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const fdds::TopicDataType* type,
                                     const char* expression, const ParameterSeq&,
                                     fdds::IContentFilter*& filter) override {
    const std::string id = expression ? expression : "";
    // One id, or ids separated by single commas, each of 1 to 10 digits.
    bool numeric = !id.empty() && id.size() <= 4096 && id.front() != ',' && id.back() != ',' &&
                   id.find(",,") == std::string::npos &&
                   std::all_of(id.begin(), id.end(), [](unsigned char c) { return std::isdigit(c) || c == ','; });
    for (size_t at = 0; numeric && at < id.size();) {
      const size_t comma = std::min(id.find(',', at), id.size());
      numeric = comma - at <= 10;
      at = comma + 1;
    }
    const auto is = [type_name](const std::string& name) {
      return type_name && (type_name == wire_type_name(name, Naming::kFormation) ||
                           type_name == wire_type_name(name, Naming::kRos2));
    };
    const bool a_state = is(msg::UavStatePubSubType().getName());
    const bool a_round = is(msg::RoundDataPubSubType().getName());
    if (!type || !(a_state || a_round) || !numeric)
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    delete static_cast<RecipientsFilter*>(filter);  // an update replaces the previous instance
    filter = new RecipientsFilter(type, id, a_round);
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<RecipientsFilter*>(filter);
    return ReturnCode_t::RETCODE_OK;
  }
};
#pragma GCC diagnostic pop

RecipientsFilterFactory g_recipients_filter;

}  // namespace

std::string recipients_text(const std::optional<std::set<int>>& to) {
  if (!to) return "*";
  std::string text = ",";
  for (int id : *to) text += std::to_string(id) + ",";
  // The IDL's bound (string<2048>): a longer list goes to everyone.
  return text.size() <= 2048 ? text : "*";
}

ContentFilter addressed_to(int id) { return {kRecipientsFilter, std::to_string(id)}; }

ContentFilter addressed_to(const std::set<int>& ids) {
  std::string expression;
  for (int id : ids) expression += (expression.empty() ? "" : ",") + std::to_string(id);
  return {kRecipientsFilter, expression};
}

ParticipantKey participant_of(const fdds::InstanceHandle_t& endpoint) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, endpoint);
  return guid.guidPrefix;
}

fdds::ContentFilteredTopic* Node::filtered(const std::string& name, const ContentFilter& filter) {
  // One filtered topic per topic and expression: its name is announced to
  // the writers with the expression, and must be unique in the participant.
  // The first one keeps the plain name (a participant with one agent has
  // one filter per topic).
  const auto key = std::make_pair(name, filter.expression);
  const auto it = filtered_.find(key);
  if (it != filtered_.end()) return it->second;
  const bool first = std::none_of(filtered_.begin(), filtered_.end(), [&](const auto& f) { return f.first.first == name; });
  std::string filtered_name = wire_topic_name(name, naming_) + "/filtered";
  if (!first) filtered_name += "/" + filter.expression;
  fdds::ContentFilteredTopic* topic = participant_->create_contentfilteredtopic(
      filtered_name, topics_.at(name), filter.expression, {}, filter.filter_class.c_str());
  if (!topic) throw DdsError("cannot filter topic " + name + " by " + filter.expression);
  filtered_[key] = topic;
  return topic;
}

Node::Node(const std::string& name, const std::string& qos_file, int domain, MissionId mission, Transport transport,
           const std::optional<Credentials>& security, Naming naming)
    : transport_(transport), naming_(naming), secure_(security.has_value()), mission_(mission),
      joined_ms_(std::chrono::duration_cast<std::chrono::milliseconds>(
                     std::chrono::system_clock::now().time_since_epoch()).count()),
      discovery_(std::make_unique<Discovery>(mission, joined_ms_, security.has_value(), owners_)) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // --log-level debug also shows Fast DDS's own warnings (by default only
  // its errors), security handshakes among them.
  if (spdlog::should_log(spdlog::level::debug)) fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load the QoS profiles " + qos_file);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("formation_participant", qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(qos_file + ": no participant profile 'formation_participant'");
  qos.name(name);
  const std::string user_data = kUserDataPrefix + to_hex(mission) + "@" + std::to_string(joined_ms_);
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
  if (transport == Transport::kUdp) {
    qos.transport().use_builtin_transports = false;
    // The profile's socket buffer sizes, which Fast DDS applies to its
    // builtin transports only.
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = qos.transport().send_socket_buffer_size;
    udp->receiveBufferSize = qos.transport().listen_socket_buffer_size;
    qos.transport().user_transports.push_back(udp);
  }
  if (security) enable_security(*security, qos);
  participant_ = factory->create_participant(domain, qos, discovery_.get(), fdds::StatusMask::none());
  if (!participant_)
    throw DdsError("cannot create the DDS participant on domain " + std::to_string(domain) +
                   (security ? " with DDS Security (Fast DDS refused the credentials " + security->certificate + ")"
                             : std::string()));
  // Every process has the filter class its readers announce (a writer would
  // evaluate it for them if its liveliness lease were infinite; the streams'
  // is not, so the readers do, on arrival).
  if (participant_->register_content_filter_factory(kRecipientsFilter, &g_recipients_filter) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot register the content filter " + std::string(kRecipientsFilter));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create the publisher or subscriber");
}

// Leaving in two stages (docs/deployment.md, "Shutdown"): the endpoints
// first, then, a moment later, the participant. Fast DDS 2.9.1 removes a
// remote participant that said goodbye by unpairing all its endpoints with
// its lock released, and only then cancels that participant's lease timer;
// a timer that fired meanwhile runs on the cleared proxy and aborts
// (PDP.cpp:1140, assertion `GUID_t::unknown() != remote_participant->m_guid`).
// At the end of a 24-UAV mission every process removes 23 to 24 others at
// once, and about one run in nine aborted. With the endpoints gone first,
// the others have nothing left to unpair when the participant's goodbye
// comes, and the window all but closes.
namespace {
std::atomic<int> g_exit_code_if_stuck{1};
}

void exit_code_if_leaving_hangs(int code) { g_exit_code_if_stuck = code; }

Node::~Node() {
  if (!participant_) return;
  // Fast DDS 2.9.1 can also deadlock while a participant leaves (a timer
  // being unregistered against a lease check, eProsima/Fast-DDS#6502): the
  // work is done by then, so a leave that takes longer than this ends the
  // process with the code its program chose (exit_code_if_leaving_hangs).
  std::mutex m;
  std::condition_variable left;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock lock(m);
    if (!left.wait_for(lock, std::chrono::seconds(10), [&] { return done; })) {
      spdlog::warn("DDS: leaving the domain did not finish within 10 s (a Fast DDS 2.9.1 teardown deadlock); "
                   "exiting without it");
      spdlog::default_logger()->flush();
      std::fflush(nullptr);
      std::_Exit(g_exit_code_if_stuck.load());
    }
  });
  participant_->delete_contained_entities();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  {
    std::lock_guard lock(m);
    done = true;
  }
  left.notify_all();
  watchdog.join();
}

}  // namespace formation::dds
