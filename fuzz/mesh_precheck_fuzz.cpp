// precheck_mesh_file, the header checks in front of assimp (assimp itself is not fuzzed). The
// first byte picks the extension the precheck dispatches on ('0' .ply, '1' .off, '2' .stl, '3'
// .obj, modulo 4), the rest is the file.
#include "data/mesh_precheck.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static constexpr const char* kSuffixes[] = {".ply", ".off", ".stl", ".obj"};
  if (size == 0) return 0;
  const std::string path = sixpack::fuzz::write_temp_file(
      sixpack::fuzz::as_text(data + 1, size - 1), kSuffixes[data[0] % 4]);
  return sixpack::fuzz::expect_errors([&] { sixpack::data::precheck_mesh_file(path); });
}
