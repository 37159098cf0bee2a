#include "formation/dds/writer_owners.h"

#include <cctype>

namespace formation::dds {

std::string owner_marker(int owner) { return "uav" + std::to_string(owner); }

int owner_from_marker(const std::string& marker) {
  if (marker.size() < 4 || marker.size() > 12 || marker.rfind("uav", 0) != 0) return -1;
  int owner = 0;
  for (size_t i = 3; i < marker.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(marker[i]))) return -1;
    owner = owner * 10 + (marker[i] - '0');
    if (owner > 1'000'000) return -1;
  }
  return owner_marker(owner) == marker ? owner : -1;  // no leading zeros: one marker per UAV
}

}  // namespace formation::dds
