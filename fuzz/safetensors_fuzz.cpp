// decode_safetensors on arbitrary bytes; whatever decodes must encode and decode again.
#include "core/safetensors.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  return sixpack::fuzz::expect_errors([&] {
    const auto file = sixpack::core::decode_safetensors(bytes, "fuzz.safetensors");
    sixpack::core::decode_safetensors(sixpack::core::encode_safetensors(file), "again");
  });
}
