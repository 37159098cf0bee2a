#pragma once
// Who wrote it (docs/distributed.md): the UAV each writer of the UAVs'
// streams speaks for, and the UAV a stream sample says it is from. A
// stream reader (node.h) takes a sample only when the two agree.

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <map>
#include <mutex>
#include <string>
#include <type_traits>

#include "formation.h"

namespace formation::dds {

// Who wrote it: the UAV a writer of a stream speaks for, as the writer
// announces it. Under DDS Security in its partition, "uav<k>", which the
// signed permissions grant UAV k's identity alone and every participant
// checks against the writer's permissions before it matches it; without
// security in its user data, "uav<k>" (unauthenticated, as is everything on
// an unsecured domain). Filled from discovery, which reports a remote
// writer before it is matched with any reader (so before any of its samples
// arrives), and by the node for its own writers.
std::string owner_marker(int owner);
// The UAV a marker names ("uav3": 3), or -1.
int owner_from_marker(const std::string& marker);

class WriterOwners {
 public:
  void set(const eprosima::fastrtps::rtps::GUID_t& writer, int owner) {
    std::lock_guard<std::mutex> lock(mutex_);
    owners_[writer] = owner;
  }
  // -1 for a writer that announced no owner, or is not known.
  int owner_of(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) const {
    const auto guid = eprosima::fastrtps::rtps::iHandle2GUID(writer);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = owners_.find(guid);
    return it == owners_.end() ? -1 : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, int> owners_;
};

// The UAV a stream sample says it is from (its key); -1 for other types.
template <class T>
int stream_sender(const T& sample) {
  if constexpr (std::is_same_v<T, msg::UavState> || std::is_same_v<T, msg::RoundData>) return sample.id();
  else return -1;
}

}  // namespace formation::dds
