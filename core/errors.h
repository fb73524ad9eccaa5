#pragma once
// Errors: every failure a user can cause (bad config, mesh, image, checkpoint, shape) is a
// sixpack::core::Error whose message names the file, key, line or op involved.
#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace sixpack::core {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Throws Error with a formatted message: fail("{}: expected {}, got {}", path, a, b).
template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

// check(cond, "...", args...) throws Error when cond is false.
template <typename... Args>
void check(bool condition, fmt::format_string<Args...> format, Args&&... args) {
  if (!condition) fail(format, std::forward<Args>(args)...);
}

}  // namespace sixpack::core
