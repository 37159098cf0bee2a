// Fuzz target: raw CDR bytes as they would arrive on a mission topic,
// through the type support every reader uses (fd::SafeType over the
// generated types) into the one check of each message type. The first byte
// picks the type. Nothing may crash: a sample that does not deserialize is
// dropped, one that does is accepted or refused with a reason.

#include <cstdint>
#include <cstring>
#include <string>

#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/planning/messages.h"

namespace {

namespace fd = formation::dds;
namespace msg = formation::msg;

template <class T, class PubSubType>
bool decode(const std::uint8_t* data, std::size_t size, T& sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  fd::SafeType<PubSubType> type;
  return type.deserialize(&payload, &sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int kind = data[0] % 7;
  ++data;
  --size;
  constexpr int kHorizon = 20;
  std::string verdict;
  switch (kind) {
    case 0: {
      msg::UavState m;
      if (decode<msg::UavState, msg::UavStatePubSubType>(data, size, m)) verdict = fd::check_uav_state(m, m.id());
      break;
    }
    case 1: {
      msg::PredictedPlan m;
      if (decode<msg::PredictedPlan, msg::PredictedPlanPubSubType>(data, size, m))
        verdict = formation::planning::check_plan(fd::from_msg(m), m.id(), kHorizon);
      break;
    }
    case 2: {
      msg::DualPrices m;
      if (decode<msg::DualPrices, msg::DualPricesPubSubType>(data, size, m)) {
        const auto prices = fd::from_msg(m);
        verdict = prices.prices ? formation::planning::check_prices(*prices.prices, m.id(), kHorizon) : prices.error;
      }
      break;
    }
    case 3: {
      msg::Threat m;
      if (decode<msg::Threat, msg::ThreatPubSubType>(data, size, m)) verdict = fd::from_msg(m).error;
      break;
    }
    case 4: {
      msg::Command m;
      if (decode<msg::Command, msg::CommandPubSubType>(data, size, m)) verdict = fd::check_command(m);
      break;
    }
    case 6: {
      msg::RoundData m;
      if (decode<msg::RoundData, msg::RoundDataPubSubType>(data, size, m)) verdict = fd::check_round(m, m.id(), kHorizon);
      break;
    }
    default: {
      msg::ConnectivityReport m;
      decode<msg::ConnectivityReport, msg::ConnectivityReportPubSubType>(data, size, m);
      break;
    }
  }
  return static_cast<int>(verdict.size() > 1u << 20);  // always 0: keeps the verdict computed
}
