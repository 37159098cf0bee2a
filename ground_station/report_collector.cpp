#include "report_collector.h"

#include <cmath>

namespace formation::ground_station {

long long unix_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void ReportCollector::put(const msg::UavState& m) {
  std::lock_guard lock(mutex_);
  heard_[m.id()] = Clock::now();
  heard_first_.emplace(m.id(), heard_[m.id()]);
  if (m.step() < 0) hello_.insert(m.id());
  else if (m.round() < 0) reports_[m.step()][m.id()] = m;
  // Clocks: the smallest (receipt − sending) of this UAV's samples, and
  // its own smallest of the station's commands (docs/deployment.md).
  if (m.sent_unix_ns() > 0) {
    const double up = static_cast<double>(unix_now_ns() - m.sent_unix_ns()) * 1e-9;
    const auto it = clocks_.up_s.find(m.id());
    if (it == clocks_.up_s.end() || up < it->second) clocks_.up_s[m.id()] = up;
  }
  if (std::isfinite(m.station_delay_s()) && std::abs(m.station_delay_s()) < 1e6)
    clocks_.down_s[m.id()] = m.station_delay_s();
  changed_.notify_all();
}

int ReportCollector::hellos() const {
  std::lock_guard lock(mutex_);
  return View(*this).hellos();
}

ReportCollector::Clock::time_point ReportCollector::last_hello() const {
  std::lock_guard lock(mutex_);
  Clock::time_point last{};
  for (int id : hello_) last = std::max(last, heard_first_.at(id));
  return last;
}

std::optional<ReportCollector::Clock::time_point> ReportCollector::heard(int id) const {
  std::lock_guard lock(mutex_);
  return View(*this).heard(id);
}

ReportCollector::ClockSamples ReportCollector::clock_samples() const {
  std::lock_guard lock(mutex_);
  return clocks_;
}

int ReportCollector::View::hellos() const { return static_cast<int>(c_.hello_.size()); }

bool ReportCollector::View::reported(int step, int id) const {
  const auto it = c_.reports_.find(step);
  return it != c_.reports_.end() && it->second.count(id) > 0;
}

int ReportCollector::View::reports(int step) const {
  const auto it = c_.reports_.find(step);
  return it == c_.reports_.end() ? 0 : static_cast<int>(it->second.size());
}

std::optional<ReportCollector::Clock::time_point> ReportCollector::View::heard(int id) const {
  const auto it = c_.heard_.find(id);
  if (it == c_.heard_.end()) return std::nullopt;
  return it->second;
}

ReportCollector::Collected ReportCollector::take(int step) {
  std::lock_guard lock(mutex_);
  Collected out;
  if (const auto it = reports_.find(step); it != reports_.end()) out.now = it->second;
  for (auto it = reports_.begin(); it != reports_.lower_bound(step); ++it) out.late[it->first] = it->second;
  reports_.erase(reports_.begin(), reports_.lower_bound(step));
  return out;
}

}  // namespace formation::ground_station
