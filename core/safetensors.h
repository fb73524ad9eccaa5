#pragma once
// The safetensors format (https://github.com/huggingface/safetensors), exactly: an 8-byte
// little-endian u64 N, N bytes of JSON header (padded with spaces to a multiple of 8), then the
// tensors' bytes packed back to back. Header entries:
//   "name": {"dtype": "F32" | "F64" | "I64", "shape": [...], "data_offsets": [begin, end]}
// with offsets relative to the data after the header, plus an optional
// "__metadata__": {string: string}. Tensors are written in name order.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/tensor.h"

namespace sixpack::core {

struct SafetensorsFile {
  std::map<std::string, Tensor<float>> f32;
  std::map<std::string, Tensor<double>> f64;
  // Integer tensors (RNG state, step counters) are 1-D; loading flattens any shape.
  std::map<std::string, std::vector<int64_t>> i64;
  std::map<std::string, std::string> metadata;
};

// In-memory encoding. A name used twice (across dtypes) or "__metadata__" is an Error.
std::vector<uint8_t> encode_safetensors(const SafetensorsFile& file);
// Parses and validates (header length, JSON, dtypes, shapes, offsets without gaps or overlaps);
// errors name `source` (the file) and the tensor.
SafetensorsFile decode_safetensors(const std::vector<uint8_t>& bytes, const std::string& source);

// Atomic write (core/io.h: temp file, fsync, rename, fsync directory) and read.
void save_safetensors(const std::string& path, const SafetensorsFile& file);
SafetensorsFile load_safetensors(const std::string& path);

}  // namespace sixpack::core
