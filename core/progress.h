#pragma once
// Progress on stderr for long commands (training, data, evaluation): a bar with ETA refreshed in
// place on a terminal; plain lines otherwise (at `log` updates and every 5 %), so logs stay short.
#include <chrono>
#include <cstdint>
#include <string>

namespace sixpack::core {

class Progress {
 public:
  // `first` is where this invocation starts (a resumed run), so the ETA uses its own pace.
  explicit Progress(std::string label, bool quiet = false, int64_t first = 0);

  // `status` follows the counts (e.g. "21.3 pairs/s  loss 0.42").
  void update(int64_t done, int64_t total, const std::string& status = "", bool log = false);

 private:
  std::string label_;
  bool quiet_, tty_;
  int64_t first_;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace sixpack::core
