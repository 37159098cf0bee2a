#include "formation/log/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace formation::log {

CLI::Option* add_log_level_option(CLI::App& app, std::string& level) {
  return app.add_option("--log-level", level, "trace, debug, info (default), warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

void add_version_flag(CLI::App& app) { app.set_version_flag("--version", std::string("uav_formation ") + FORMATION_VERSION); }

void init(const std::string& name, const std::string& level) {
  // Colour only on a terminal; stderr keeps the order of the program's lines.
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level.empty() ? "info" : level));
  // Warnings and errors reach the file at once, also when the process is killed next.
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

}  // namespace formation::log
