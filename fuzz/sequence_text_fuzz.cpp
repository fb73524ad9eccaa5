// The sequence folder's text files: meta.txt, then one frame's pose.json against its instances.
// Input: the meta text, then optionally a NUL byte followed by the pose JSON.
#include "data/sequence_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input = sixpack::fuzz::as_text(data, size);
  const size_t split = input.find('\0');
  return sixpack::fuzz::expect_errors([&] {
    const auto instances = sixpack::data::parse_meta(input.substr(0, split), "0000_meta.txt");
    if (split == std::string::npos) return;
    sixpack::data::parse_pose_json(input.substr(split + 1), "0000_pose.json", instances);
  });
}
