#include "core/json.h"

#include "core/errors.h"
#include "core/io.h"
#include "core/limits.h"

namespace sixpack::core {

void check_json_depth(std::string_view text, const std::string& where) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      check(++depth <= limits::kJsonDepth, "{}: invalid JSON: nested deeper than {} levels", where,
            limits::kJsonDepth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

nlohmann::json parse_json(const std::string& text, const std::string& where) {
  check_json_depth(text, where);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail("{}: invalid JSON: {}", where, e.what());
  }
}

nlohmann::json read_json(const std::string& path) {
  return parse_json(read_text(path, limits::kJsonBytes), path);
}

}  // namespace sixpack::core
