#pragma once
// JSON read from files, within core/limits.h's size and nesting bounds.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace sixpack::core {

// Parses `text`; an Error "WHERE: invalid JSON: ..." when it is not JSON or nests deeper than
// limits::kJsonDepth.
nlohmann::json parse_json(const std::string& text, const std::string& where);
// parse_json of the file, which may hold at most limits::kJsonBytes.
nlohmann::json read_json(const std::string& path);
// An Error naming `where` when `text` nests arrays and objects deeper than limits::kJsonDepth
// (strings skipped); the parser would accept it, but printing or copying it recurses per level.
void check_json_depth(std::string_view text, const std::string& where);

}  // namespace sixpack::core
