#include "core/safetensors.h"

#include <fmt/ranges.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>

#include "core/errors.h"
#include "core/finite.h"
#include "core/io.h"
#include "core/json.h"
#include "core/limits.h"

namespace sixpack::core {

// The format is little-endian; raw memcpy of tensor data is only right on such a host.
static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes little-endian");

namespace {

using nlohmann::json;

constexpr const char* kMetadata = "__metadata__";

// Bytes per element, 0 for a dtype we do not read.
uint64_t dtype_size(const std::string& dtype) {
  if (dtype == "F32") return 4;
  if (dtype == "F64" || dtype == "I64") return 8;
  return 0;
}

struct Entry {
  std::string dtype;
  Shape shape;
  const void* data;
  uint64_t bytes;
};

template <typename T>
void add_entry(std::map<std::string, Entry>& entries, const std::string& name, const char* dtype,
               Shape shape, const T* data, size_t count) {
  check(name != kMetadata, "safetensors: '{}' cannot name a tensor", name);
  const bool added =
      entries.emplace(name, Entry{dtype, std::move(shape), data, count * sizeof(T)}).second;
  check(added, "safetensors: tensor name '{}' is used by two dtypes", name);
}

// A non-negative JSON integer, or an error naming what it was meant to be.
uint64_t unsigned_field(const json& v, const std::string& source, const std::string& name,
                        const char* what) {
  check(v.is_number_unsigned(), "{}: tensor '{}': {} must be a non-negative integer, got {}",
        source, name, what, v.is_primitive() ? v.dump() : std::string("an ") + v.type_name());
  return v.get<uint64_t>();
}

// Element count of a shape; saturates at the u64 maximum (it then never matches a byte count).
uint64_t element_count(const std::vector<uint64_t>& shape) {
  if (std::find(shape.begin(), shape.end(), 0) != shape.end()) return 0;
  uint64_t n = 1;
  for (uint64_t d : shape) {
    if (n > std::numeric_limits<uint64_t>::max() / d) return std::numeric_limits<uint64_t>::max();
    n *= d;
  }
  return n;
}

template <typename T>
Tensor<T> tensor_from(const uint8_t* bytes, const std::vector<uint64_t>& dims,
                      const std::string& source, const std::string& name) {
  check(dims.size() <= 4, "{}: tensor '{}': rank {} is not supported (at most 4)", source, name,
        dims.size());
  Tensor<T> t(Shape(dims.begin(), dims.end()));
  // An empty tensor has no storage: memcpy from or to a null pointer is undefined even for 0 bytes.
  if (t.numel() > 0) std::memcpy(t.data(), bytes, static_cast<size_t>(t.numel()) * sizeof(T));
  check_all_finite(std::span<const T>(t.data(), static_cast<size_t>(t.numel())),
                   fmt::format("{}: tensor '{}'", source, name));
  return t;
}

struct Span {
  uint64_t begin, end;
  std::string name;
};

// Reads one tensor entry of the header into `file`; returns its byte range.
Span decode_entry(const std::string& name, const json& entry, const uint8_t* data,
                  uint64_t data_size, const std::string& source, SafetensorsFile& file) {
  check(entry.is_object(), "{}: tensor '{}': entry is not a JSON object", source, name);
  const auto dtype_it = entry.find("dtype");
  check(dtype_it != entry.end() && dtype_it->is_string(), "{}: tensor '{}': missing dtype", source,
        name);
  const std::string dtype = dtype_it->get<std::string>();
  const uint64_t element = dtype_size(dtype);
  check(element != 0, "{}: tensor '{}': unsupported dtype '{}' (expected F32, F64 or I64)", source,
        name, dtype);
  const auto shape_it = entry.find("shape");
  check(shape_it != entry.end() && shape_it->is_array(), "{}: tensor '{}': missing shape array",
        source, name);
  std::vector<uint64_t> dims;
  for (const json& d : *shape_it) dims.push_back(unsigned_field(d, source, name, "a dimension"));
  const auto offsets_it = entry.find("data_offsets");
  check(offsets_it != entry.end() && offsets_it->is_array() && offsets_it->size() == 2,
        "{}: tensor '{}': data_offsets must be [begin, end]", source, name);
  const uint64_t begin = unsigned_field((*offsets_it)[0], source, name, "data_offsets");
  const uint64_t end = unsigned_field((*offsets_it)[1], source, name, "data_offsets");
  check(begin <= end && end <= data_size,
        "{}: tensor '{}': data_offsets [{}, {}] are outside the {} data bytes", source, name, begin,
        end, data_size);
  const uint64_t count = element_count(dims);
  check(count <= (end - begin) / element && count * element == end - begin,
        "{}: tensor '{}': data_offsets [{}, {}] hold {} bytes, but shape [{}] is {} elements of "
        "{} bytes ({})",
        source, name, begin, end, end - begin, fmt::join(dims, ", "), count, element, dtype);

  const uint8_t* bytes = data + begin;
  if (dtype == "F32") {
    file.f32.emplace(name, tensor_from<float>(bytes, dims, source, name));
  } else if (dtype == "F64") {
    file.f64.emplace(name, tensor_from<double>(bytes, dims, source, name));
  } else {
    std::vector<int64_t> values(count);
    if (count > 0) std::memcpy(values.data(), bytes, count * sizeof(int64_t));
    file.i64.emplace(name, std::move(values));
  }
  return {begin, end, name};
}

}  // namespace

std::vector<uint8_t> encode_safetensors(const SafetensorsFile& file) {
  std::map<std::string, Entry> entries;
  for (const auto& [name, t] : file.f32)
    add_entry(entries, name, "F32", t.shape(), t.data(), t.values().size());
  for (const auto& [name, t] : file.f64)
    add_entry(entries, name, "F64", t.shape(), t.data(), t.values().size());
  for (const auto& [name, v] : file.i64) {
    add_entry(entries, name, "I64", {static_cast<int64_t>(v.size())}, v.data(), v.size());
  }
  json header = json::object();
  uint64_t offset = 0;
  for (const auto& [name, e] : entries) {
    header[name] = {
        {"dtype", e.dtype}, {"shape", e.shape}, {"data_offsets", {offset, offset + e.bytes}}};
    offset += e.bytes;
  }
  if (!file.metadata.empty()) header[kMetadata] = file.metadata;
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');  // keeps the tensor data 8-byte aligned

  std::vector<uint8_t> bytes(8 + text.size() + offset);
  const uint64_t header_size = text.size();
  std::memcpy(bytes.data(), &header_size, 8);
  std::memcpy(bytes.data() + 8, text.data(), text.size());
  uint8_t* out = bytes.data() + 8 + text.size();
  for (const auto& [name, e] : entries) {
    if (e.bytes > 0) std::memcpy(out, e.data, e.bytes);
    out += e.bytes;
  }
  return bytes;
}

SafetensorsFile decode_safetensors(const std::vector<uint8_t>& bytes, const std::string& source) {
  check(bytes.size() >= 8, "{}: not a safetensors file: {} bytes, need at least 8", source,
        bytes.size());
  uint64_t header_size = 0;
  std::memcpy(&header_size, bytes.data(), 8);
  check(header_size <= bytes.size() - 8, "{}: header length {} exceeds the {} bytes after it",
        source, header_size, bytes.size() - 8);
  check(header_size <= limits::kSafetensorsHeaderBytes,
        "{}: header length {} exceeds the format's limit of {} bytes", source, header_size,
        limits::kSafetensorsHeaderBytes);
  const auto* text = reinterpret_cast<const char*>(bytes.data() + 8);
  check_json_depth({text, header_size}, fmt::format("{}: header", source));
  json header;
  try {
    header = json::parse(text, text + header_size);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number overflow
    fail("{}: header is not valid JSON: {}", source, e.what());
  }
  check(header.is_object(), "{}: header is not a JSON object", source);

  SafetensorsFile file;
  const uint8_t* data = bytes.data() + 8 + header_size;
  const uint64_t data_size = bytes.size() - 8 - header_size;
  std::vector<Span> spans;
  for (const auto& [name, entry] : header.items()) {
    if (name != kMetadata) {
      spans.push_back(decode_entry(name, entry, data, data_size, source, file));
      continue;
    }
    check(entry.is_object(), "{}: __metadata__ is not a JSON object", source);
    for (const auto& [key, value] : entry.items()) {
      check(value.is_string(), "{}: __metadata__ '{}' is not a string", source, key);
      file.metadata.emplace(key, value.get<std::string>());
    }
  }
  // The tensors must tile the data exactly: sorted by start, each begins where the last ended.
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  uint64_t expected = 0;
  for (const Span& s : spans) {
    check(s.begin == expected, "{}: tensor '{}' starts at byte {}, expected {} ({})", source,
          s.name, s.begin, expected, s.begin < expected ? "overlap" : "gap");
    expected = s.end;
  }
  check(expected == data_size, "{}: {} data bytes, but the tensors cover {}", source, data_size,
        expected);
  return file;
}

void save_safetensors(const std::string& path, const SafetensorsFile& file) {
  std::vector<uint8_t> bytes;
  try {
    bytes = encode_safetensors(file);
  } catch (const Error& e) {
    fail("{}: {}", path, e.what());
  }
  write_bytes_atomic(path, bytes);
}

SafetensorsFile load_safetensors(const std::string& path) {
  return decode_safetensors(read_bytes(path), path);
}

}  // namespace sixpack::core
