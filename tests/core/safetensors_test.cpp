#include "core/safetensors.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "core/io.h"
#include "tests/testing/temp_dir.h"

namespace sixpack::core {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Safetensors : public testing::TempDirTest {
 protected:
  // Writes `bytes` to a file and returns the message of the Error loading it raises.
  std::string load_error(const std::vector<uint8_t>& bytes) {
    const std::string file = path("bad.safetensors");
    write_bytes_atomic(file, bytes);
    try {
      load_safetensors(file);
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(file));
      return e.what();
    }
    ADD_FAILURE() << "loading did not fail";
    return "";
  }
};

// A file made of a given header text (padded to 8 bytes) and data.
std::vector<uint8_t> raw_file(std::string header, size_t data_bytes) {
  header.append((8 - header.size() % 8) % 8, ' ');
  std::vector<uint8_t> bytes(8 + header.size() + data_bytes, 0);
  const uint64_t n = header.size();
  std::memcpy(bytes.data(), &n, 8);
  std::memcpy(bytes.data() + 8, header.data(), header.size());
  return bytes;
}

TEST_F(Safetensors, RoundTrip) {
  SafetensorsFile file;
  file.f32.emplace("net.conv1.w", Tensor<float>({2, 3, 1, 1}, {1, -2, 3.5f, 4, 5, 6}));
  file.f32.emplace("net.scalar", Tensor<float>({}, {7.25f}));
  file.f32.emplace("net.empty", Tensor<float>({0, 3}));
  file.f64.emplace("adam.m", Tensor<double>({3}, {0.1, -1e-300, 1e300}));
  file.i64["rng"] = {-1, 0, int64_t(1) << 62};
  file.metadata["format"] = "sixpack";
  file.metadata["step"] = "12";
  save_safetensors(path("a.safetensors"), file);
  const SafetensorsFile back = load_safetensors(path("a.safetensors"));
  ASSERT_EQ(back.f32.size(), 3u);
  EXPECT_EQ(back.f32.at("net.conv1.w").shape(), (Shape{2, 3, 1, 1}));
  EXPECT_EQ(back.f32.at("net.conv1.w").values(), file.f32.at("net.conv1.w").values());
  EXPECT_EQ(back.f32.at("net.scalar").shape(), Shape{});
  EXPECT_EQ(back.f32.at("net.scalar")[0], 7.25f);
  EXPECT_EQ(back.f32.at("net.empty").shape(), (Shape{0, 3}));
  EXPECT_EQ(back.f64.at("adam.m").values(), file.f64.at("adam.m").values());
  EXPECT_EQ(back.i64.at("rng"), file.i64.at("rng"));
  EXPECT_EQ(back.metadata, file.metadata);
  // The header length is a multiple of 8, so the data is 8-byte aligned.
  const std::vector<uint8_t> bytes = read_bytes(path("a.safetensors"));
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ(n % 8, 0u);
}

TEST_F(Safetensors, ByteExactLayoutOfATinyFile) {
  SafetensorsFile file;
  file.f32.emplace("a", Tensor<float>({2}, {1.0f, 2.0f}));
  const std::vector<uint8_t> bytes = encode_safetensors(file);
  const std::string header = R"({"a":{"data_offsets":[0,8],"dtype":"F32","shape":[2]}})";  // 54
  ASSERT_EQ(bytes.size(), 8u + 56u + 8u);
  const std::vector<uint8_t> length(bytes.begin(), bytes.begin() + 8);
  EXPECT_EQ(length, (std::vector<uint8_t>{56, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(std::string(bytes.begin() + 8, bytes.begin() + 64), header + "  ");
  // 1.0f = 0x3f800000, 2.0f = 0x40000000, little-endian.
  const std::vector<uint8_t> data(bytes.begin() + 64, bytes.end());
  EXPECT_EQ(data, (std::vector<uint8_t>{0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40}));
  // And a hand-written file with the same layout decodes.
  std::vector<uint8_t> hand = raw_file(header, 8);
  std::memcpy(hand.data() + 64, data.data(), 8);
  EXPECT_EQ(decode_safetensors(hand, "hand").f32.at("a").values(), (std::vector<float>{1, 2}));
}

TEST_F(Safetensors, NameUsedByTwoDtypesIsAnError) {
  SafetensorsFile file;
  file.f32.emplace("x", Tensor<float>({1}));
  file.f64.emplace("x", Tensor<double>({1}));
  try {
    save_safetensors(path("dup.safetensors"), file);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("dup.safetensors"));
    EXPECT_THAT(e.what(), HasSubstr("'x'"));
  }
  EXPECT_FALSE(fs::exists(path("dup.safetensors")));
}

TEST_F(Safetensors, TruncatedFile) {
  EXPECT_THAT(load_error({1, 2, 3}), HasSubstr("need at least 8"));
  SafetensorsFile file;
  file.f64.emplace("w", Tensor<double>({4}, 1.0));
  std::vector<uint8_t> bytes = encode_safetensors(file);
  bytes.resize(bytes.size() - 8);  // last element cut off
  EXPECT_THAT(load_error(bytes), HasSubstr("tensor 'w'"));
}

TEST_F(Safetensors, HeaderLengthLargerThanFile) {
  std::vector<uint8_t> bytes = raw_file("{}", 0);
  const uint64_t n = 1000;
  std::memcpy(bytes.data(), &n, 8);
  EXPECT_THAT(load_error(bytes), HasSubstr("header length 1000 exceeds the 8 bytes"));
}

TEST_F(Safetensors, BadDtype) {
  const std::string message =
      load_error(raw_file(R"({"h":{"dtype":"F16","shape":[2],"data_offsets":[0,4]}})", 4));
  EXPECT_THAT(message, HasSubstr("tensor 'h'"));
  EXPECT_THAT(message, HasSubstr("unsupported dtype 'F16'"));
}

TEST_F(Safetensors, OffsetsMismatchedWithShape) {
  const std::string message =
      load_error(raw_file(R"({"w":{"dtype":"F32","shape":[2,3],"data_offsets":[0,20]}})", 20));
  EXPECT_THAT(message, HasSubstr("tensor 'w'"));
  EXPECT_THAT(message, HasSubstr("hold 20 bytes"));
  EXPECT_THAT(load_error(raw_file(R"({"w":{"dtype":"F32","shape":[-1],"data_offsets":[0,4]}})", 4)),
              HasSubstr("non-negative"));
}

TEST_F(Safetensors, GapsAndOverlapsAreErrors) {
  const std::string two = R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                          R"("b":{"dtype":"F32","shape":[1],"data_offsets":[B,E]}})";
  const auto with = [&](const char* b, const char* e) {
    std::string h = two;
    h.replace(h.find('B'), 1, b);
    h.replace(h.find('E'), 1, e);
    return h;
  };
  EXPECT_THAT(load_error(raw_file(with("8", "12"), 12)), HasSubstr("gap"));
  EXPECT_THAT(load_error(raw_file(with("0", "4"), 8)), HasSubstr("overlap"));
  EXPECT_THAT(load_error(raw_file(with("4", "8"), 12)),
              HasSubstr("12 data bytes, but the tensors cover 8"));
  EXPECT_NO_THROW(decode_safetensors(raw_file(with("4", "8"), 8), "ok"));
}

TEST_F(Safetensors, NonFiniteValuesAreNamedByTensorAndElement) {
  SafetensorsFile file;
  file.f32.emplace("model.w", Tensor<float>({3}, {1, std::nanf(""), 3}));
  EXPECT_THAT(load_error(encode_safetensors(file)),
              HasSubstr("tensor 'model.w': element 1: expected a finite number, got nan"));
  file.f32.clear();
  file.f64.emplace("optim.m", Tensor<double>({2}, {1, -INFINITY}));
  EXPECT_THAT(load_error(encode_safetensors(file)),
              HasSubstr("tensor 'optim.m': element 1: expected a finite number, got -inf"));
}

TEST_F(Safetensors, DeeplyNestedHeaderIsRefusedBeforeParsing) {
  const std::string deep = "{\"a\": {\"dtype\": \"F32\", \"shape\": " + std::string(100000, '[') +
                           std::string(100000, ']') + "}}";
  EXPECT_THAT(load_error(raw_file(deep, 0)),
              HasSubstr("header: invalid JSON: nested deeper than 64 levels"));
}

TEST_F(Safetensors, NonJsonHeader) {
  EXPECT_THAT(load_error(raw_file("{\"a\": [1, 2", 0)), HasSubstr("header is not valid JSON"));
  // nlohmann throws out_of_range, not parse_error, for a number too large for a double.
  EXPECT_THAT(load_error(raw_file("{\"a\": 1e999}", 0)), HasSubstr("header is not valid JSON"));
  EXPECT_THAT(load_error(raw_file("[1, 2]", 0)), HasSubstr("header is not a JSON object"));
}

}  // namespace
}  // namespace sixpack::core
