#include "formation/log/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/spdlog.h>

#include <memory>

namespace formation::log {

namespace {
thread_local std::string t_name;

// %N: the thread's name when it has one, else the logger's.
class NameFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    if (t_name.empty()) dest.append(msg.logger_name.begin(), msg.logger_name.end());
    else dest.append(t_name.data(), t_name.data() + t_name.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<NameFlag>(); }
};
}  // namespace

void set_thread_name(const std::string& name) { t_name = name; }

CLI::Option* add_log_level_option(CLI::App& app, std::string& level) {
  return app.add_option("--log-level", level, "trace, debug, info (default), warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

void add_version_flag(CLI::App& app) { app.set_version_flag("--version", std::string("uav_formation ") + FORMATION_VERSION); }

void init(const std::string& name, const std::string& level) {
  // Colour only on a terminal; stderr keeps the order of the program's lines.
  auto logger = spdlog::stderr_color_mt(name);
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<NameFlag>('N').set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%N] [%^%l%$] %v");
  logger->set_formatter(std::move(formatter));
  logger->set_level(spdlog::level::from_str(level.empty() ? "info" : level));
  // Warnings and errors reach the file at once, also when the process is killed next.
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

}  // namespace formation::log
