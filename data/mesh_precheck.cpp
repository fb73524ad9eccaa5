#include "data/mesh_precheck.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/text.h"
#include "data/limits.h"

namespace sixpack::data {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The first `bytes` bytes of the file (fewer when it is shorter).
std::string head(const std::string& path, uint64_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string text(bytes, '\0');
  in.read(text.data(), static_cast<std::streamsize>(bytes));
  text.resize(static_cast<size_t>(in.gcount()));
  return text;
}

uint64_t whole_number(const std::string& token, const std::string& where, const char* what) {
  uint64_t n = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), n);
  core::check(error == std::errc() && end == token.data() + token.size(),
              "{}: the {} count '{}' is not a whole number", where, what, token);
  return n;
}

// Declared counts of vertices and faces against the limits, and their bytes against the file's.
struct Declared {
  uint64_t vertices = 0, faces = 0;
  uint64_t min_bytes = 0;  // the fewest bytes the declared elements can take
};

void check_declared(const Declared& d, uint64_t data_bytes, const std::string& path) {
  core::check(d.vertices <= limits::kMeshVertices,
              "{}: declares {} vertices, more than the {} a mesh may have", path, d.vertices,
              limits::kMeshVertices);
  core::check(d.faces <= limits::kMeshFaces,
              "{}: declares {} faces, more than the {} a mesh may have", path, d.faces,
              limits::kMeshFaces);
  core::check(d.min_bytes <= data_bytes,
              "{}: declares {} vertices and {} faces, which take at least {} bytes, but it has "
              "{} bytes of data",
              path, d.vertices, d.faces, d.min_bytes, data_bytes);
}

uint64_t ply_type_size(const std::string& type) {
  static const std::map<std::string, uint64_t> kSizes = {
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(type);
  return it == kSizes.end() ? 1 : it->second;
}

// One element of a PLY header and the fewest bytes one of them takes.
struct PlyElement {
  std::string name;
  uint64_t count = 0, bytes = 0;
};

void precheck_ply(const std::string& path, uint64_t size) {
  const std::string text = head(path, std::min<uint64_t>(size, limits::kMeshHeaderBytes));
  const size_t end = text.find("end_header");
  if (text.rfind("ply", 0) != 0) return;  // not a PLY: assimp says so
  core::check(end != std::string::npos, "{}: no end_header in its first {} bytes", path,
              limits::kMeshHeaderBytes);
  std::istringstream lines(text.substr(0, end));
  bool ascii = false;
  std::vector<PlyElement> elements;
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    const std::vector<std::string> w = core::split_words(line);
    const std::string where = fmt::format("{}:{}", path, number);
    if (w.size() >= 2 && w[0] == "format") ascii = w[1] == "ascii";
    if (w.size() >= 3 && w[0] == "element")
      elements.push_back({w[1], whole_number(w[2], where, "element"), 0});
    if (w.size() >= 3 && w[0] == "property" && !elements.empty())
      elements.back().bytes += ascii ? 2 : ply_type_size(w[1] == "list" ? w[2] : w[1]);
  }
  Declared d;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") d.vertices = e.count;
    if (e.name == "face") d.faces = e.count;
  }
  const size_t line_end = text.find('\n', end);
  const uint64_t data_bytes = size - (line_end == std::string::npos ? text.size() : line_end + 1);
  check_declared(d, data_bytes, path);
  for (const PlyElement& e : elements) {
    // No element may outnumber the faces' limit, so the products below cannot overflow.
    core::check(e.count <= limits::kMeshFaces, "{}: declares {} '{}' elements, more than {}", path,
                e.count, e.name, limits::kMeshFaces);
    d.min_bytes += e.count * e.bytes;
  }
  check_declared(d, data_bytes, path);
}

void precheck_off(const std::string& path, uint64_t size) {
  const std::string text = head(path, std::min<uint64_t>(size, limits::kMeshHeaderBytes));
  std::istringstream lines(text);
  std::vector<std::string> words;  // the OFF keyword and the three counts, comments skipped
  std::string line;
  while (words.size() < 4 && std::getline(lines, line)) {
    std::istringstream in(line.substr(0, line.find('#')));
    for (std::string word; words.size() < 4 && in >> word;) words.push_back(word);
  }
  if (words.empty() || !std::string_view(words[0]).ends_with("OFF")) return;  // assimp says so
  core::check(words.size() == 4, "{}: no vertex, face and edge counts after '{}'", path, words[0]);
  Declared d;
  d.vertices = whole_number(words[1], path, "vertex");
  d.faces = whole_number(words[2], path, "face");
  check_declared(d, size, path);
  d.min_bytes = d.vertices * 6 + d.faces * 2;  // "0 0 0\n" and "0\n"
  check_declared(d, size, path);
}

void precheck_stl(const std::string& path, uint64_t size) {
  const std::string text = head(path, 84);
  if (text.rfind("solid", 0) == 0) return;  // ASCII: no counts to believe
  core::check(text.size() == 84, "{}: a binary STL needs an 84-byte header, the file has {} bytes",
              path, size);
  uint32_t triangles = 0;
  std::memcpy(&triangles, text.data() + 80, sizeof(triangles));  // little-endian, as the host
  check_declared({0, triangles, uint64_t{50} * triangles}, size - 84, path);
}

// Calls `line(number, start)` for each line of the file with its first limits::kObjLineBytes
// bytes, in bounded memory whatever the lines' lengths.
template <typename Line>
void for_each_line_start(const std::string& path, Line line) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 65536> chunk{};
  std::string start;
  int number = 1;
  bool kept = true;
  while (in.read(chunk.data(), chunk.size()) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      const char c = chunk[static_cast<size_t>(i)];
      if (c == '\n') {
        line(number++, start);
        start.clear();
        kept = true;
      } else if (kept && start.size() < limits::kObjLineBytes) {
        start += c;
      } else {
        kept = false;
      }
    }
  }
  if (!start.empty()) line(number, start);
}

std::string trimmed(std::string_view s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return "";
  return std::string(s.substr(first, s.find_last_not_of(" \t\r") + 1 - first));
}

void precheck_obj(const std::string& path) {
  Declared d;
  for_each_line_start(path, [&](int number, const std::string& start) {
    if (start.starts_with("v ") || start.starts_with("v\t")) ++d.vertices;
    if (start.starts_with("f ") || start.starts_with("f\t")) ++d.faces;
    if (!start.starts_with("mtllib ") && !start.starts_with("mtllib\t")) return;
    std::string name = trimmed(std::string_view(start).substr(6));
    std::replace(name.begin(), name.end(), '\\', '/');  // MTLs named on Windows
    const fs::path mtl = fs::path(path).parent_path() / name;
    core::check(fs::is_regular_file(mtl), "{}:{}: its material file '{}' is missing ({})", path,
                number, name, mtl.string());
  });
  check_declared(d, 0, path);
}

}  // namespace

void precheck_mesh_file(const std::string& path) {
  const uint64_t size = fs::file_size(path);
  core::check(size <= limits::kMeshBytes, "{}: {} bytes, more than the {} a mesh file may have",
              path, size, limits::kMeshBytes);
  const std::string extension = lower(fs::path(path).extension().string());
  if (extension == ".ply") precheck_ply(path, size);
  if (extension == ".off") precheck_off(path, size);
  if (extension == ".stl") precheck_stl(path, size);
  if (extension == ".obj") precheck_obj(path);
}

}  // namespace sixpack::data
