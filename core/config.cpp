#include "core/config.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "core/io.h"
#include "core/limits.h"

namespace sixpack::core {
namespace {

// ---- YAML 1.2 core-schema scalars -------------------------------------------------------------

// A plain (unquoted, untagged) scalar: the only kind that can be a number or a bool.
bool is_plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "?"; }

template <typename T>
std::optional<T> from_chars_all(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

bool is_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string_view without_sign(std::string_view s) {
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  return s;
}

// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?, matched by hand: std::regex recurses per
// character and overflows the stack on long input.
bool is_core_number(std::string_view s) {
  s = without_sign(s);
  const size_t e = s.find_first_of("eE");
  if (e != std::string_view::npos && !is_digits(without_sign(s.substr(e + 1)))) return false;
  const std::string_view mantissa = s.substr(0, e);
  const size_t dot = mantissa.find('.');
  if (dot == std::string_view::npos) return is_digits(mantissa);
  const std::string_view whole = mantissa.substr(0, dot), fraction = mantissa.substr(dot + 1);
  if (whole.empty()) return is_digits(fraction);
  return is_digits(whole) && (fraction.empty() || is_digits(fraction));
}

std::optional<int64_t> parse_int(const std::string& s) {
  if (!is_digits(without_sign(s))) return std::nullopt;
  return from_chars_all<int64_t>(s);
}

std::optional<double> parse_double(const std::string& s) {
  const std::string_view unsigned_part = without_sign(s);
  if (unsigned_part == ".inf" || unsigned_part == ".Inf" || unsigned_part == ".INF") {
    return s[0] == '-' ? -std::numeric_limits<double>::infinity()
                       : std::numeric_limits<double>::infinity();
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  if (!is_core_number(s)) return std::nullopt;
  return from_chars_all<double>(s);
}

std::optional<bool> parse_bool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

// A string as a YAML double-quoted scalar (JSON string syntax is a subset of it).
std::string quoted(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Shortest text that reads back as the same double and stays a double (never a bare integer).
std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string format_list(const std::vector<double>& values) {
  std::vector<std::string> parts;
  parts.reserve(values.size());
  for (double v : values) parts.push_back(format_double(v));
  return fmt::format("[{}]", fmt::join(parts, ", "));
}

std::string format_value(const ConfigValue& value) {
  struct Formatter {
    std::string operator()(int64_t v) const { return fmt::format("{}", v); }
    std::string operator()(double v) const { return format_double(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return quoted(v); }
    std::string operator()(const std::vector<double>& v) const { return format_list(v); }
  };
  return std::visit(Formatter{}, value);
}

// Flow-style YAML for an added key's value. Plain scalars stay plain (so their type survives a
// reload) unless they contain flow indicators, in which case they are strings anyway.
std::string to_flow(const YAML::Node& n, bool in_flow) {
  if (n.IsNull()) return "null";
  if (n.IsScalar()) {
    const bool plain_ok =
        is_plain(n) && !(in_flow && n.Scalar().find_first_of(",[]{}") != std::string::npos);
    return plain_ok ? n.Scalar() : quoted(n.Scalar());
  }
  std::vector<std::string> parts;
  for (const auto& e : n) {
    parts.push_back(n.IsMap() ? to_flow(e.first, true) + ": " + to_flow(e.second, true)
                              : to_flow(e, true));
  }
  const std::string body = fmt::format("{}", fmt::join(parts, ", "));
  return n.IsMap() ? "{" + body + "}" : "[" + body + "]";
}

// The "got ..." part of a message.
std::string describe(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "null";
  return is_plain(n) ? fmt::format("'{}'", n.Scalar()) : quoted(n.Scalar());
}

// ---- Conversion of one node to a field's type ------------------------------------------------

struct ValueError {
  std::string message;  // "expected ..., got ..."
  YAML::Mark mark;      // where, when not the node itself (a list element)
};

[[noreturn]] void reject(const std::string& expected, const YAML::Node& n) {
  throw ValueError{fmt::format("expected {}, got {}", expected, describe(n)),
                   YAML::Mark::null_mark()};
}

// ---- Limits (core/limits.h) --------------------------------------------------------------------

// What a document may still hold with its aliases expanded.
struct YamlBudget {
  int64_t nodes = limits::kYamlNodes;
  uint64_t bytes = limits::kYamlExpandedBytes;
};

// Throws ValueError naming `path` (the key above `n`) when `n` nests deeper than
// limits::kYamlDepth, holds a scalar longer than limits::kScalarLength, or exceeds `budget` once
// its aliases are expanded: yaml-cpp shares an aliased node, but to_flow and convert copy it at
// every use.
void check_limits(const YAML::Node& n, const std::string& path, int depth, YamlBudget& budget) {
  const auto over = [&](const std::string& message) {
    throw ValueError{path + ": " + message, n.Mark()};
  };
  if (--budget.nodes < 0) {
    over(fmt::format("expected at most {} YAML nodes with aliases expanded, got more",
                     limits::kYamlNodes));
  }
  if (depth > limits::kYamlDepth) {
    over(fmt::format("expected maps and lists nested at most {} deep, got deeper",
                     limits::kYamlDepth));
  }
  if (n.IsScalar()) {
    const size_t size = n.Scalar().size();
    if (size > limits::kScalarLength) {
      over(fmt::format("expected a scalar of at most {} characters, got {}", limits::kScalarLength,
                       size));
    }
    if (size > budget.bytes) {
      over(fmt::format("expected at most {} characters of scalars with aliases expanded, got more",
                       limits::kYamlExpandedBytes));
    }
    budget.bytes -= size;
  }
  for (const auto& e : n) {
    if (!n.IsMap()) {
      check_limits(e, path, depth + 1, budget);
      continue;
    }
    check_limits(e.first, path, depth + 1, budget);
    const std::string key = e.first.IsScalar() ? e.first.Scalar() : "?";
    check_limits(e.second, path == "(root)" ? key : path + "." + key, depth + 1, budget);
  }
}

// Where the first two documents of a YAML text start (their root node's position, or the
// document's when it has none); the nodes are not built.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;

  explicit DocumentStarts(const std::string& text) {
    std::istringstream in(text);
    YAML::Parser parser(in);
    // Never YAML::LoadAll: on a ',' after a top-level flow node or quoted scalar ("[1],", found
    // by fuzz/config_fuzz) yaml-cpp 0.7 returns empty documents for ever, without consuming it.
    while (marks.size() < 2 && parser.HandleNextDocument(*this)) {
    }
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    marks.push_back(mark);
    root_pending_ = true;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (root_pending_) marks.back() = mark;
    root_pending_ = false;
  }
  bool root_pending_ = false;
};

// The one document of `text` (Null when empty), within the limits; `path` names it in errors.
// Throws YAML::Exception for a syntax error and ValueError for a second document or a limit.
YAML::Node load_document(const std::string& text, const std::string& path) {
  const DocumentStarts starts(text);
  if (starts.marks.size() > 1) {
    throw ValueError{path +
                         ": expected one YAML document, got more (after '---', or text after "
                         "the first value)",
                     starts.marks[1]};
  }
  const YAML::Node root = YAML::Load(text);
  YamlBudget budget;
  check_limits(root, path, 0, budget);
  return root;
}

// `text` cut to a length a message can show.
std::string abbreviated(const std::string& text) {
  constexpr size_t kShown = 60;
  if (text.size() <= kShown + 20) return text;
  return fmt::format("{}... ({} characters)", text.substr(0, kShown), text.size());
}

double to_number(const YAML::Node& n, const std::string& expected) {
  if (!is_plain(n)) reject(expected, n);
  const auto v = parse_double(n.Scalar());
  if (!v) reject(expected, n);
  return *v;
}

ConfigValue convert(const ConfigField& f, const YAML::Node& n) {
  struct Converter {
    const ConfigField& f;
    const YAML::Node& n;
    ConfigValue operator()(int64_t) const {
      const auto v = is_plain(n) ? parse_int(n.Scalar()) : std::nullopt;
      if (!v) reject("an integer", n);
      if (*v < f.int_lo || *v > f.int_hi) {
        reject(fmt::format("an integer in [{}, {}]", f.int_lo, f.int_hi), n);
      }
      return *v;
    }
    ConfigValue operator()(double) const {
      const double v = to_number(n, "a number");
      if (!(v >= f.lo && v <= f.hi)) reject(fmt::format("a number in [{}, {}]", f.lo, f.hi), n);
      return v;
    }
    ConfigValue operator()(bool) const {
      const auto v = is_plain(n) ? parse_bool(n.Scalar()) : std::nullopt;
      if (!v) reject("true or false", n);
      return *v;
    }
    ConfigValue operator()(const std::string&) const {
      if (!n.IsScalar()) reject("a string", n);
      const std::string& s = n.Scalar();
      if (!f.choices.empty() &&
          std::find(f.choices.begin(), f.choices.end(), s) == f.choices.end()) {
        std::vector<std::string> names;
        for (const auto& c : f.choices) names.push_back("'" + c + "'");
        reject(fmt::format("one of {}", fmt::join(names, ", ")), n);
      }
      return s;
    }
    ConfigValue operator()(const std::vector<double>&) const {
      const std::string what =
          f.list_size ? fmt::format("a list of {} numbers", f.list_size) : "a list of numbers";
      if (!n.IsSequence()) reject(what, n);
      std::vector<double> out;
      for (const auto& e : n) {
        try {
          out.push_back(to_number(e, "a number"));
        } catch (ValueError& err) {
          err.message =
              fmt::format("expected {}, got {} at index {}", what, describe(e), out.size());
          err.mark = e.Mark();
          throw;
        }
      }
      if (f.list_size && out.size() != f.list_size) {
        throw ValueError{fmt::format("expected {}, got {}", what, out.size()),
                         YAML::Mark::null_mark()};
      }
      return out;
    }
  };
  return std::visit(Converter{f, n}, f.value);
}

// ---- Paths ------------------------------------------------------------------------------------

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
    parts.push_back(path.substr(start, dot - start));
  }
  parts.push_back(path.substr(start));
  return parts;
}

// [A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*, within limits::kScalarLength.
bool valid_path(const std::string& path) {
  const auto key_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  const std::vector<std::string> parts = split_path(path);
  return path.size() <= limits::kScalarLength &&
         std::all_of(parts.begin(), parts.end(), [&](const std::string& part) {
           return !part.empty() && std::all_of(part.begin(), part.end(), key_char);
         });
}

std::string join_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string parent_path(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string last_segment(const std::string& path) { return path.substr(path.rfind('.') + 1); }

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

const char* type_name(const ConfigValue& v) {
  static const char* names[] = {"an integer", "a number", "a bool", "a string", "a number list"};
  return names[v.index()];
}

}  // namespace

// ---- ConfigSchema -----------------------------------------------------------------------------

int ConfigSchema::find(const std::string& path) const {
  for (size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].path == path) return static_cast<int>(i);
  }
  return -1;
}

bool ConfigSchema::is_section(const std::string& path) const {
  if (path.empty()) return true;
  return std::any_of(fields_.begin(), fields_.end(), [&](const ConfigField& f) {
    return f.path.size() > path.size() && f.path.compare(0, path.size(), path) == 0 &&
           f.path[path.size()] == '.';
  });
}

ConfigSchema& ConfigSchema::add(ConfigField field) {
  check(valid_path(field.path), "config schema: '{}': expected a dotted path of [A-Za-z0-9_-]",
        field.path);
  check(find(field.path) < 0, "config schema: '{}' declared twice", field.path);
  check(!is_section(field.path), "config schema: '{}' is already a section", field.path);
  for (std::string p = parent_path(field.path); !p.empty(); p = parent_path(p)) {
    check(find(p) < 0, "config schema: '{}' is below the value '{}'", field.path, p);
  }
  try {
    convert(field, YAML::Load(format_value(field.value)));
  } catch (const ValueError& e) {
    fail("config schema: default of '{}': {}", field.path, e.message);
  }
  fields_.push_back(std::move(field));
  return *this;
}

ConfigSchema& ConfigSchema::add_int(const std::string& path, int64_t def, int64_t lo, int64_t hi,
                                    std::string doc) {
  return add({.path = path, .value = def, .int_lo = lo, .int_hi = hi, .doc = std::move(doc)});
}

ConfigSchema& ConfigSchema::add_double(const std::string& path, double def, double lo, double hi,
                                       std::string doc) {
  return add({.path = path, .value = def, .lo = lo, .hi = hi, .doc = std::move(doc)});
}

ConfigSchema& ConfigSchema::add_bool(const std::string& path, bool def, std::string doc) {
  return add({.path = path, .value = def, .doc = std::move(doc)});
}

ConfigSchema& ConfigSchema::add_string(const std::string& path, std::string def,
                                       std::vector<std::string> choices, std::string doc) {
  return add({.path = path,
              .value = std::move(def),
              .choices = std::move(choices),
              .doc = std::move(doc)});
}

ConfigSchema& ConfigSchema::add_double_list(const std::string& path, std::vector<double> def,
                                            size_t n, std::string doc) {
  return add({.path = path, .value = std::move(def), .list_size = n, .doc = std::move(doc)});
}

ConfigSchema& ConfigSchema::require(const std::string& path) {
  const int i = find(path);
  check(i >= 0, "config schema: require('{}'): no such field", path);
  fields_[i].required = true;
  return *this;
}

namespace {

std::string constraint_text(const ConfigField& f) {
  if (std::holds_alternative<int64_t>(f.value))
    return fmt::format(" in [{}, {}]", f.int_lo, f.int_hi);
  if (std::holds_alternative<double>(f.value)) return fmt::format(" in [{}, {}]", f.lo, f.hi);
  if (!f.choices.empty()) return fmt::format(" one of {}", fmt::join(f.choices, "|"));
  if (f.list_size) return fmt::format(" of {}", f.list_size);
  return "";
}

}  // namespace

std::string ConfigSchema::help() const {
  std::string out;
  for (const auto& f : fields_) {
    const std::string def = f.required ? "required" : "default " + format_value(f.value);
    out += fmt::format("{}: {}{}, {}. {}\n", f.path, type_name(f.value), constraint_text(f), def,
                       f.doc);
  }
  return out;
}

// ---- Resolution: file, then overrides, then the required check --------------------------------

class ConfigResolver {
 public:
  explicit ConfigResolver(const ConfigSchema& schema) : schema_(schema) {
    config_.fields_ = schema.fields();
    given_.assign(config_.fields_.size(), false);
  }

  void apply_yaml(const std::string& text, const std::string& file) {
    const Origin origin = file_origin(file);
    YAML::Node root;
    try {
      root = load_document(text, "(root)");
    } catch (const YAML::Exception& e) {
      return errors_.push_back(fmt::format("{}: invalid YAML: {}", origin.at(e.mark), e.msg));
    } catch (const ValueError& e) {
      return errors_.push_back(fmt::format("{}: {}", origin.at(e.mark), e.message));
    }
    if (root.IsNull()) return;  // an empty file: all defaults
    if (!root.IsMap())
      return error(origin.at(root.Mark()), "(root)", "expected a map, got " + describe(root));
    walk_map(root, "", origin);
  }

  void apply_override(const std::string& text) {
    const Origin origin{fmt::format("override '{}'", abbreviated(text)), false};
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      return errors_.push_back(origin.label + ": expected KEY=VALUE, got " +
                               (eq == 0 ? "an empty key" : "no '='"));
    }
    const std::string key = text.substr(0, eq), value_text = text.substr(eq + 1);
    if (key.size() > limits::kScalarLength) {
      return error(origin.label, abbreviated(key),
                   fmt::format("expected a key of at most {} characters, got {}",
                               limits::kScalarLength, key.size()));
    }
    YAML::Node value;
    try {
      value = value_text.empty() ? YAML::Node(std::string()) : load_document(value_text, key);
    } catch (const YAML::Exception& e) {
      return error(origin.label, key, "expected a YAML value, got invalid YAML: " + e.msg);
    } catch (const ValueError& e) {
      return errors_.push_back(origin.label + ": " + e.message);
    }
    if (key[0] == '+') return add_key(key.substr(1), value, origin.label);
    assign(key, YAML::Mark::null_mark(), value, origin);
  }

  Config finish(const std::string& where) {
    for (size_t i = 0; i < given_.size(); ++i) {
      if (config_.fields_[i].required && !given_[i]) {
        error(where, config_.fields_[i].path, "expected a value (required key), got none");
      }
    }
    if (!errors_.empty()) fail("{}", fmt::join(errors_, "\n"));
    for (size_t i = 0; i < given_.size(); ++i) config_.fields_[i].given = given_[i];
    return config_;
  }

 private:
  // Where a node came from: a file (positions from yaml-cpp marks) or an override (one label).
  struct Origin {
    std::string label;
    bool has_marks;
    std::string at(const YAML::Mark& m) const {
      if (!has_marks || m.is_null()) return label;
      return fmt::format("{}:{}:{}", label, m.line + 1, m.column + 1);
    }
  };
  static Origin file_origin(const std::string& file) { return {file, true}; }

  void error(const std::string& where, const std::string& path, const std::string& message) {
    errors_.push_back(fmt::format("{}: {}: {}", where, path, message));
  }

  // yaml-cpp keeps duplicate keys, so they are caught here, per map.
  void walk_map(const YAML::Node& map, const std::string& prefix, const Origin& origin) {
    std::unordered_map<std::string, int> first_line;
    for (const auto& entry : map) {  // keeps each entry alive: `it->first` dangles
      const YAML::Node &key = entry.first, &value = entry.second;
      const std::string where = origin.at(key.Mark());
      if (!key.IsScalar() || key.Scalar().empty()) {
        error(where, prefix.empty() ? "(root)" : prefix,
              "expected a non-empty scalar key, got " + describe(key));
        continue;
      }
      const std::string& name = key.Scalar();
      const std::string path = join_path(prefix, name);
      if (const auto [seen, fresh] = first_line.emplace(name, key.Mark().line + 1); !fresh) {
        error(where, path,
              fmt::format("expected each key once, got a duplicate (first at line {})",
                          seen->second));
        continue;
      }
      if (prefix.empty() && name[0] == '+') {
        add_key(name.substr(1), value, where);
      } else if (name.find('.') != std::string::npos) {
        error(where, path, "expected a key without dots (nest maps instead), got '" + name + "'");
      } else {
        assign(path, key.Mark(), value, origin);
      }
    }
  }

  void assign(const std::string& path, const YAML::Mark& key_mark, const YAML::Node& value,
              const Origin& origin) {
    const YAML::Mark value_mark =
        value.IsNull() || value.Mark().is_null() ? key_mark : value.Mark();
    if (const int i = schema_.find(path); i >= 0) {
      try {
        config_.fields_[i].value = convert(schema_.fields()[i], value);
        given_[i] = true;
      } catch (const ValueError& e) {
        error(origin.at(e.mark.is_null() ? value_mark : e.mark), path, e.message);
      }
    } else if (schema_.is_section(path)) {
      if (value.IsMap()) {
        walk_map(value, path, origin);
      } else if (!value.IsNull()) {  // an empty section is fine: its fields keep their defaults
        error(origin.at(value_mark), path, "expected a map, got " + describe(value));
      }
    } else if (auto* added = find_added(path)) {
      added->yaml = to_flow(value, false);
    } else {
      error(origin.at(key_mark), path, unknown_key_message(path));
    }
  }

  void add_key(const std::string& path, const YAML::Node& value, const std::string& where) {
    std::string clash;
    if (!valid_path(path)) {
      return error(where, "+" + path, "expected a dotted key of [A-Za-z0-9_-], got '" + path + "'");
    }
    if (schema_.find(path) >= 0 || schema_.is_section(path)) {
      clash = "a key of the schema (drop the '+' to override it)";
    } else if (find_added(path)) {
      clash = "a key added before (drop the '+' to override it)";
    }
    for (std::string p = parent_path(path); !p.empty() && clash.empty(); p = parent_path(p)) {
      if (schema_.find(p) >= 0) clash = fmt::format("a key below the value '{}'", p);
    }
    if (!clash.empty()) return error(where, path, "expected a new key, got " + clash);
    config_.added_.push_back({path, to_flow(value, false)});
  }

  Config::Added* find_added(const std::string& path) {
    for (auto& a : config_.added_) {
      if (a.path == path) return &a;
    }
    return nullptr;
  }

  std::string unknown_key_message(const std::string& path) const {
    std::string best;
    size_t best_distance = std::max<size_t>(2, path.size() / 3) + 1;
    auto consider = [&](const std::string& candidate) {
      size_t d = edit_distance(path, candidate);
      if (last_segment(candidate) == last_segment(path)) d = std::min<size_t>(d, 1);
      if (d < best_distance) best = candidate, best_distance = d;
    };
    for (const auto& f : schema_.fields()) {
      consider(f.path);
      for (std::string p = parent_path(f.path); !p.empty(); p = parent_path(p)) consider(p);
    }
    if (!best.empty())
      return fmt::format("expected a known key, got unknown key (did you mean '{}'?)", best);
    std::string section = parent_path(path);
    while (!schema_.is_section(section)) section = parent_path(section);
    std::vector<std::string> children;
    for (const auto& f : schema_.fields()) {
      if (!section.empty() && f.path.rfind(section + ".", 0) != 0) continue;
      const std::string child =
          split_path(f.path)[section.empty() ? 0 : split_path(section).size()];
      if (std::find(children.begin(), children.end(), child) == children.end())
        children.push_back(child);
    }
    return fmt::format("expected a known key, got unknown key (known {}: {})",
                       section.empty() ? "at top level" : "under '" + section + "'",
                       fmt::join(children, ", "));
  }

  const ConfigSchema& schema_;
  Config config_;
  std::vector<bool> given_;
  std::vector<std::string> errors_;
};

// ---- Config -----------------------------------------------------------------------------------

Config Config::parse(const ConfigSchema& schema, const std::string& yaml, const std::string& name,
                     const std::vector<std::string>& overrides) {
  ConfigResolver resolver(schema);
  resolver.apply_yaml(yaml, name);
  for (const auto& o : overrides) resolver.apply_override(o);
  return resolver.finish(name);
}

Config Config::load(const ConfigSchema& schema, const std::string& path,
                    const std::vector<std::string>& overrides) {
  return parse(schema, read_text(path, limits::kConfigBytes), path, overrides);
}

Config Config::defaults(const ConfigSchema& schema, const std::vector<std::string>& overrides) {
  ConfigResolver resolver(schema);
  for (const auto& o : overrides) resolver.apply_override(o);
  return resolver.finish("defaults");
}

const ConfigField& Config::field(const std::string& path) const {
  for (const auto& f : fields_) {
    if (f.path == path) return f;
  }
  fail("config: no key '{}'", path);
}

ConfigValue Config::added_value(const std::string& path, const ConfigValue& type_like) const {
  for (const auto& a : added_) {
    if (a.path != path) continue;
    const ConfigField unbounded{.path = path,
                                .value = type_like,
                                .lo = -std::numeric_limits<double>::infinity(),
                                .hi = std::numeric_limits<double>::infinity(),
                                .int_lo = std::numeric_limits<int64_t>::min(),
                                .int_hi = std::numeric_limits<int64_t>::max()};
    try {
      return convert(unbounded, YAML::Load(a.yaml));
    } catch (const ValueError& e) {
      fail("config: +{}: {}", path, e.message);
    }
  }
  fail("config: no key '{}' (neither in the schema nor added with +)", path);
}

template <typename T>
T Config::get(const std::string& path, const char* type) const {
  const bool in_schema = std::any_of(fields_.begin(), fields_.end(),
                                     [&](const ConfigField& f) { return f.path == path; });
  const ConfigValue value = in_schema ? field(path).value : added_value(path, T{});
  const T* v = std::get_if<T>(&value);
  check(v != nullptr, "config: '{}' is {}, not {}", path, type_name(value), type);
  return *v;
}

int64_t Config::get_int(const std::string& path) const { return get<int64_t>(path, "an integer"); }
double Config::get_double(const std::string& path) const { return get<double>(path, "a number"); }
bool Config::get_bool(const std::string& path) const { return get<bool>(path, "a bool"); }
std::string Config::get_string(const std::string& path) const {
  return get<std::string>(path, "a string");
}
std::vector<double> Config::get_double_list(const std::string& path) const {
  return get<std::vector<double>>(path, "a number list");
}

bool Config::has(const std::string& path) const {
  return std::any_of(fields_.begin(), fields_.end(),
                     [&](const auto& f) { return f.path == path; }) ||
         std::any_of(added_.begin(), added_.end(), [&](const auto& a) { return a.path == path; });
}

namespace {

// Nested-map view of the dotted paths, in first-seen order.
struct YamlTree {
  std::string key, value{}, doc{};
  std::vector<YamlTree> children{};

  void insert(const std::vector<std::string>& parts, size_t depth, const std::string& v,
              const std::string& d) {
    auto it = std::find_if(children.begin(), children.end(),
                           [&](const YamlTree& c) { return c.key == parts[depth]; });
    if (it == children.end()) it = children.insert(children.end(), YamlTree{parts[depth]});
    if (depth + 1 == parts.size()) {
      it->value = v, it->doc = d;
    } else {
      it->insert(parts, depth + 1, v, d);
    }
  }

  void write(std::string& out, int indent, bool with_docs) const {
    for (const auto& c : children) {
      out += std::string(indent, ' ') + c.key + ":";
      if (c.children.empty()) {
        out += " " + c.value;
        if (with_docs && !c.doc.empty()) out += "  # " + c.doc;
        out += "\n";
      } else {
        out += "\n";
        c.write(out, indent + 2, with_docs);
      }
    }
  }
};

}  // namespace

namespace {

std::string fields_yaml(const std::vector<ConfigField>& fields,
                        const std::vector<Config::Added>& added, bool docs, bool given_only) {
  YamlTree root;
  for (const auto& f : fields)
    if (!given_only || f.given) root.insert(split_path(f.path), 0, format_value(f.value), f.doc);
  std::string out;
  root.write(out, 0, docs);
  for (const auto& a : added) out += fmt::format("+{}: {}\n", a.path, a.yaml);
  return out;
}

}  // namespace

std::string Config::to_yaml(Comments comments) const {
  return fields_yaml(fields_, added_, comments == Comments::kDocs, false);
}

std::string Config::hash() const { return fnv1a_hex(to_yaml()); }

std::string Config::given_hash() const {
  return fnv1a_hex(fields_yaml(fields_, added_, false, true));
}

void Config::save(const std::string& path) const {
  write_text_atomic(path, to_yaml(Comments::kDocs));
}

}  // namespace sixpack::core
