#include "autograd/product_threads.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <utility>

#include "core/errors.h"

namespace sixpack::autograd {

namespace {
// Per calling thread: evaluation's track threads never see another thread's setting.
thread_local int tl_product_threads = 1;

// Polls (about 50 microseconds) before sleeping: a forward pass's products follow each other
// within microseconds, and a sleeping helper takes tens of them to wake.
constexpr int kSpins = 2000;

template <typename Ready>
void spin_until(const Ready& ready) {
  for (int i = 0; i < kSpins && !ready(); ++i) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

// A calling thread's helper. claimed_ says who runs the current task's second half: whoever
// exchanges it from false first, so it runs once whichever thread is late.
class Helper {
 public:
  Helper() : thread_([this] { loop(); }) {}
  ~Helper() {
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_one();
    thread_.join();
  }
  Helper(const Helper&) = delete;
  Helper& operator=(const Helper&) = delete;

  void run(const std::function<void(int)>& half) {
    task_ = &half;
    done_.store(false, std::memory_order_relaxed);
    claimed_.store(false, std::memory_order_release);  // publishes task_ and done_
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_one();
    try {
      half(0);
    } catch (...) {
      finish(false);  // the helper may be using the caller's data: let it end first
      throw;
    }
    finish(true);
  }

 private:
  // Runs the second half here if the helper has not taken it (when `run_late_half`), else waits
  // for the helper and rethrows what its half threw.
  void finish(bool run_late_half) {
    if (!claimed_.exchange(true, std::memory_order_acq_rel)) {
      if (run_late_half) (*task_)(1);  // the helper is late: not worth waiting for
      return;
    }
    spin_until([&] { return done_.load(std::memory_order_acquire); });
    done_.wait(false, std::memory_order_acquire);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

  void loop() {
    uint64_t seen = 0;
    while (true) {
      spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
      generation_.wait(seen, std::memory_order_acquire);
      seen = generation_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) return;
      if (!claimed_.exchange(true, std::memory_order_acq_rel)) {
        try {
          (*task_)(1);
        } catch (...) {
          error_ = std::current_exception();  // published by done_
        }
        done_.store(true, std::memory_order_release);
        done_.notify_one();
      }
    }
  }

  const std::function<void(int)>* task_ = nullptr;
  std::exception_ptr error_;  // thrown by the helper's half
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> claimed_{true};
  std::atomic<bool> done_{true};
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts after the fields it reads are set
};

thread_local std::unique_ptr<Helper> tl_helper;
}  // namespace

void set_product_threads(int threads) {
  core::check(threads >= 1, "product threads must be at least 1, got {}", threads);
  tl_product_threads = std::min(threads, 2);
}

int product_threads() { return tl_product_threads; }

namespace detail {

void run_halves(const std::function<void(int half)>& half) {
  if (!tl_helper) tl_helper = std::make_unique<Helper>();
  tl_helper->run(half);
}

}  // namespace detail
}  // namespace sixpack::autograd
