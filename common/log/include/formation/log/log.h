#pragma once
// Every program's log: spdlog on stderr, one line per event with its time,
// the program (or UAV) and the level, e.g.
//   [2026-12-14 15:20:01.123] [ground_station] [info] mission start: 6 agents heard
// stdout keeps the results a program prints for people and scripts.

#include <CLI/CLI.hpp>
#include <string>

namespace formation::log {

// --log-level trace|debug|info|warn|error|off (default info) into `level`.
CLI::Option* add_log_level_option(CLI::App& app, std::string& level);

// --version: prints "uav_formation X.Y.Z" (the project's version) and exits 0.
void add_version_flag(CLI::App& app);

// The default logger from now on, named `name` ("ground_station", "uav 3").
void init(const std::string& name, const std::string& level);

// The name this thread's lines carry instead of the logger's: each agent of
// a process that hosts several (uav_agent --ids) logs as its own UAV.
void set_thread_name(const std::string& name);

}  // namespace formation::log
