#pragma once
// Shared by the fuzz targets: bad input must end in core::Error, which is the expected outcome;
// any other exception escapes to libFuzzer, which reports it as a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/errors.h"

namespace sixpack::fuzz {

inline std::string as_text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `body`, swallowing core::Error only.
template <typename Body>
int expect_errors(Body&& body) {
  try {
    body();
  } catch (const core::Error&) {
  }
  return 0;
}

// For entry points that only read files: writes `bytes` to one file per process (named with
// `suffix`, which some readers dispatch on) in the temp folder and returns its path.
inline std::string write_temp_file(const std::string& bytes, const std::string& suffix) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("sixpack_fuzz_" + std::to_string(getpid()) + suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path.string();
}

}  // namespace sixpack::fuzz
