#include "core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

namespace sixpack::core {

Progress::Progress(std::string label, bool quiet, int64_t first)
    : label_(std::move(label)), quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), first_(first) {}

void Progress::update(int64_t done, int64_t total, const std::string& status, bool log) {
  if (quiet_ || total <= 0) return;
  const int percent = static_cast<int>(100 * done / total);
  const bool step_of_five = percent / 5 != last_percent_ / 5;
  last_percent_ = percent;
  if (!tty_ && !log && !step_of_five && done != total) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double pace = done > first_ ? elapsed / static_cast<double>(done - first_) : 0.0;
  const std::string text = fmt::format("{} {}/{} {:3d}%  {}  ETA {:.0f}s", label_, done, total,
                                       percent, status, pace * static_cast<double>(total - done));
  if (tty_) {
    const int filled = percent * 20 / 100;
    fmt::print(stderr, "\r[{:<20}] {:<70}", std::string(static_cast<size_t>(filled), '#'), text);
    if (done == total) fmt::print(stderr, "\n");
  } else {
    fmt::print(stderr, "{}\n", text);
  }
}

}  // namespace sixpack::core
