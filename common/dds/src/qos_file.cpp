#include "formation/dds/qos_file.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <spdlog/spdlog.h>

namespace formation::dds {

std::string default_qos_file() {
  namespace fs = std::filesystem;
  std::string passed_over;  // a FASTRTPS_DEFAULT_PROFILES_FILE without this project's profiles
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env && *env) {
    if (!fs::is_regular_file(env))
      throw std::runtime_error(std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + env + ": no such file");
    // Set for the whole machine (a ROS 2 setup does), it may hold another
    // project's profiles only: this project's installed ones are used then.
    try {
      check_qos_profiles(env);
      return env;
    } catch (const std::runtime_error& e) {
      passed_over = e.what();
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program's directory (/proc/self/exe): give --qos FILE");
  const fs::path beside = exe.parent_path().parent_path() / "share" / "uav_formation" / "dds" / "formation_qos.xml";
  if (fs::is_regular_file(beside)) {
    if (!passed_over.empty())
      spdlog::warn("FASTRTPS_DEFAULT_PROFILES_FILE: {}; using {} instead", passed_over, beside.string());
    return beside.string();
  }
  if (!passed_over.empty()) throw std::runtime_error(passed_over + ", and " + beside.string() + " does not exist");
  throw std::runtime_error("no QoS profiles: " + beside.string() +
                           " does not exist; give --qos FILE or set FASTRTPS_DEFAULT_PROFILES_FILE");
}

void check_qos_profiles(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the QoS profiles");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  const std::string hint = " (this project's profiles: share/uav_formation/dds/formation_qos.xml; a "
                           "FASTRTPS_DEFAULT_PROFILES_FILE set for another project lacks them)";
  for (const char* name : {"formation_participant", "stream_writer", "stream_reader", "peer_stream_reader", "latched_writer",
                           "latched_reader"})
    if (!std::regex_search(xml, std::regex(std::string("profile_name\\s*=\\s*\"") + name + "\"")))
      throw std::runtime_error(path + ": no QoS profile '" + name + "'" + hint);
}

}  // namespace formation::dds
