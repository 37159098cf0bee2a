#include "formation/dds/naming.h"

#include <stdexcept>

namespace formation::dds {

namespace {
constexpr char kIdlModule[] = "formation::msg::";
}

std::string wire_topic_name(const std::string& topic, Naming naming) {
  return naming == Naming::kRos2 ? "rt/" + topic : topic;
}

std::string wire_type_name(const std::string& idl_type_name, Naming naming) {
  if (naming == Naming::kFormation) return idl_type_name;
  const std::string module = kIdlModule;
  const std::string type = idl_type_name.rfind(module, 0) == 0 ? idl_type_name.substr(module.size()) : std::string();
  if (type.empty() || type.find(':') != std::string::npos)
    throw std::invalid_argument("type " + idl_type_name + " is not in module formation::msg: it has no ROS 2 name");
  return std::string(kRos2Package) + "::msg::dds_::" + type + "_";
}

const char* to_text(Naming naming) { return naming == Naming::kRos2 ? "ros2" : "formation"; }

}  // namespace formation::dds
