#include "journal.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace formation::ground_station {

namespace fs = std::filesystem;

void Journal::append(const std::vector<std::string>& lines) {
  if (failed_ || closed_ || lines.empty()) return;
  if (!out_.is_open()) {
    out_.open(path_, std::ios::out | std::ios::trunc);
    if (out_) out_ << header_;
  }
  for (const auto& line : lines) out_ << line;
  out_.flush();
  if (!out_) fail();
}

void Journal::resume() {
  std::error_code error;
  if (failed_ || closed_ || !fs::is_regular_file(path_, error)) return;
  {
    const auto size = fs::file_size(path_, error);
    std::string text(error ? 0 : size, '\0');
    std::ifstream in(path_, std::ios::binary);
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
    const auto whole = text.rfind('\n');
    const auto keep = whole == std::string::npos ? 0 : whole + 1;
    if (keep != text.size()) fs::resize_file(path_, keep, error);
    if (error) {
      errno = error.value();
      fail();
      return;
    }
    if (keep == 0) return;  // not even the header: the first append writes it
  }
  out_.open(path_, std::ios::out | std::ios::app);
  if (!out_) fail();
}

void Journal::fail() {
  const int error = errno;
  failed_ = true;
  out_.close();
  // Only a file this journal made (never, say, a device at that path).
  std::error_code ignored;
  if (fs::is_regular_file(path_, ignored)) fs::remove(path_, ignored);
  spdlog::warn("cannot write {} as the mission flies ({}): it is written at the end only", path_,
               std::strerror(error));
}

}  // namespace formation::ground_station
