// Captures samples of a mission flown with --ros2-names from the wire: it
// joins the domain as a Fast DDS participant, reads the ROS 2-named topics
// (rt/...) with the ROS 2 type names, and writes, for the first telling sample of
// each type, the CDR payload exactly as it arrived (<Type>.cdr, with its
// encapsulation header) and the fields as the IDL's generated code reads
// them (<Type>.json: 64-bit integers as decimal strings, NaN as null).
// tests/ros2/decode_test.cjs decodes the .cdr from the .msg definitions and
// must find the same fields.
//
//   wire_capture --domain N --out DIR [--seconds S] [--security KEYS [--identity observer]]
// Exit 0 when every type was captured, 1 when the time ran out first.
#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "formation/dds/naming.h"
#include "formation/dds/sample_json.h"
#include "formation/dds/security.h"
#include "formationPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace dds = formation::dds;
namespace msg = formation::msg;
using nlohmann::json;
using formation::dds::to_json;

// The generated type, keeping a copy of the last payload it deserialized:
// DataReader::take deserializes on the taking thread, so the bytes of the
// sample just taken are `last`.
template <class PubSubType>
class CapturingType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    last.assign(payload->data, payload->data + payload->length);
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      return false;
    }
  }
  thread_local static std::vector<unsigned char> last;
};
template <class PubSubType>
thread_local std::vector<unsigned char> CapturingType<PubSubType>::last;

// One type's capture: the first telling sample of any of its topics.
class Capture {
 public:
  explicit Capture(std::filesystem::path out) : out_(std::move(out)) {}
  bool done() const { return done_; }
  void keep(const std::string& type, const std::vector<unsigned char>& bytes, const json& fields,
            const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    std::ofstream(out_ / (type + ".cdr"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(out_ / (type + ".json")) << json{{"topic", topic}, {"fields", fields}}.dump(1) << "\n";
    std::printf("wire_capture: %s from %s, %zu bytes\n", type.c_str(), topic.c_str(), bytes.size());
    std::fflush(stdout);
    done_ = true;
  }

 private:
  std::filesystem::path out_;
  std::mutex mutex_;
  std::atomic<bool> done_{false};
};

// A sample worth capturing: one whose sequences and figures are filled in
// (a hello, or a step's first command, would leave most of the layout
// unexercised).
bool telling(const msg::UavState& s) { return s.step() >= 1 && s.round() == -1 && !s.links().empty(); }
bool telling(const msg::RoundData& r) {
  return r.plan().step() >= 1 && !r.plan().positions().empty() && !r.prices().couplings().empty();
}
bool telling(const msg::ConnectivityReport& c) { return c.step() >= 1 && !c.edges().empty(); }
// A lockstep step command, or a real-time mission's start (with its epoch).
bool telling(const msg::Command& c) {
  const std::string kind = c.kind().to_string();
  return (kind == "step" && c.step() >= 1) || (kind == "start" && c.epoch_ns() != 0);
}
bool telling(const msg::Threat& t) { return t.active(); }

template <class T, class PubSubType>
class CaptureListener : public fdds::DataReaderListener {
 public:
  CaptureListener(Capture& capture, std::string type, std::string topic)
      : capture_(capture), type_(std::move(type)), topic_(std::move(topic)) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data && telling(sample)) capture_.keep(type_, CapturingType<PubSubType>::last, to_json(sample), topic_);
  }

 private:
  Capture& capture_;
  std::string type_, topic_;
};

class Capturer {
 public:
  // With `credentials`, a participant of a secure mission (the keystore's
  // observer identity: it may read every topic).
  Capturer(int domain, const std::filesystem::path& out, const std::optional<dds::Credentials>& credentials)
      : out_(out) {
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    if (credentials) dds::enable_security(*credentials, qos);
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos);
    if (!participant_) throw std::runtime_error("cannot join domain " + std::to_string(domain));
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    // Under DDS Security each UAV writes its streams in its own partition
    // (docs/security.md): the streams are read in all of them.
    fdds::SubscriberQos streams = fdds::SUBSCRIBER_QOS_DEFAULT;
    if (credentials) streams.partition().push_back("uav*");
    streams_subscriber_ = participant_->create_subscriber(streams);
  }
  ~Capturer() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  // Every topic in `topics` read as the ROS 2 name of PubSubType's type;
  // `latched`: transient local, for the ground station's latched topics;
  // `stream`: one of the UAVs' streams.
  template <class T, class PubSubType>
  void read(const std::vector<std::string>& topics, bool latched = false, bool stream = false) {
    fdds::TypeSupport type(new CapturingType<PubSubType>());
    const std::string idl_name = type.get_type_name();
    const std::string short_name = idl_name.substr(idl_name.rfind(':') + 1);
    const std::string wire_type = dds::wire_type_name(idl_name, dds::Naming::kRos2);
    type.register_type(participant_, wire_type);
    captures_.push_back(std::make_unique<Capture>(out_));
    for (const auto& name : topics) {
      const std::string wire_topic = dds::wire_topic_name(name, dds::Naming::kRos2);
      fdds::Topic* topic = participant_->create_topic(wire_topic, wire_type, fdds::TOPIC_QOS_DEFAULT);
      listeners_.push_back(std::make_unique<CaptureListener<T, PubSubType>>(*captures_.back(), short_name, wire_topic));
      fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
      qos.data_sharing().off();  // every sample through the transport (and, secure, the crypto plugin)
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
      if (!(stream ? streams_subscriber_ : subscriber_)->create_datareader(topic, qos, listeners_.back().get()))
        throw std::runtime_error("cannot read " + wire_topic);
    }
  }
  bool all_captured() const {
    for (const auto& c : captures_)
      if (!c->done()) return false;
    return true;
  }

 private:
  std::filesystem::path out_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Subscriber* streams_subscriber_ = nullptr;
  std::vector<std::unique_ptr<Capture>> captures_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Captures one sample of each type from a --ros2-names mission"};
  int domain = 0;
  double seconds = 60;
  std::string out;
  app.add_option("--domain", domain)->required()->check(CLI::Range(0, 232));
  app.add_option("--out", out)->required();
  app.add_option("--seconds", seconds)->check(CLI::Range(1.0, 600.0));
  std::string keystore, identity = "observer";
  app.add_option("--security", keystore, "a DDS Security keystore (deploy/keystore.sh) of a secure mission");
  app.add_option("--identity", identity, "the identity in it to read with (default: observer)");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(out);
  try {
    std::optional<formation::dds::Credentials> credentials;
    if (!keystore.empty()) credentials = formation::dds::load_credentials(keystore, identity);
    Capturer capturer(domain, out, credentials);
    capturer.read<msg::UavState, msg::UavStatePubSubType>({"uav/state"}, false, true);
    capturer.read<msg::RoundData, msg::RoundDataPubSubType>({"uav/round"}, false, true);
    capturer.read<msg::Threat, msg::ThreatPubSubType>({"formation/threats"}, true);
    capturer.read<msg::Command, msg::CommandPubSubType>({"formation/commands"}, true);
    capturer.read<msg::ConnectivityReport, msg::ConnectivityReportPubSubType>({"formation/connectivity"});
    std::printf("wire_capture: reading on domain %d\n", domain);
    std::fflush(stdout);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!capturer.all_captured() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!capturer.all_captured()) {
      std::fprintf(stderr, "wire_capture: not every type arrived in %.0f s\n", seconds);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wire_capture: %s\n", e.what());
    return 1;
  }
  return 0;
}
