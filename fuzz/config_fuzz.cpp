// Config::parse and its overrides. Input: YAML text, then optionally a NUL byte followed by one
// override per line.
#include <sstream>

#include "core/config.h"
#include "fuzz/fuzz_support.h"

namespace {

using sixpack::core::Config;
using sixpack::core::ConfigSchema;

// One field of every kind, nested like the real schemas.
const ConfigSchema& schema() {
  static const ConfigSchema s = [] {
    ConfigSchema c;
    c.add_int("train.steps", 10, 1, 1000, "steps")
        .add_double("train.lr", 1e-3, 0.0, 1.0, "learning rate")
        .add_bool("train.augment", true, "augment")
        .add_string("data.split", "train", {"train", "val"}, "split")
        .add_string("data.root", "", {}, "root")
        .add_double_list("model.scale", {1.0, 2.0, 3.0}, 3, "scale")
        .add_double_list("model.any", {}, 0, "any length")
        .add_int("seed", 0, 0, 1 << 30, "seed");
    return c;
  }();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input = sixpack::fuzz::as_text(data, size);
  const size_t split = input.find('\0');
  std::vector<std::string> overrides;
  if (split != std::string::npos) {
    std::istringstream lines(input.substr(split + 1));
    for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  }
  return sixpack::fuzz::expect_errors([&] {
    const Config config = Config::parse(schema(), input.substr(0, split), "fuzz.yaml", overrides);
    // What a run does with a config: write it, hash it, read it back.
    const Config again = Config::parse(schema(), config.to_yaml(), "again.yaml");
    if (again.hash() != config.hash()) __builtin_trap();  // to_yaml must round-trip
  });
}
