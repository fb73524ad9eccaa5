// The pose and intrinsics strings: parse_pose on the text, load_intrinsics on it as a file (it
// has no string entry point).
#include "core/camera.h"
#include "core/se3.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = sixpack::fuzz::as_text(data, size);
  sixpack::fuzz::expect_errors([&] {
    const auto pose = sixpack::core::parse_pose(text, "fuzz pose");
    sixpack::core::parse_pose(sixpack::core::format_pose(pose), "formatted pose");
  });
  const std::string path = sixpack::fuzz::write_temp_file(text, "_intrinsics.txt");
  return sixpack::fuzz::expect_errors([&] { sixpack::core::load_intrinsics(path); });
}
