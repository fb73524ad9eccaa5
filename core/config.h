#pragma once
// Strictly validated configuration: a schema declared in code by the consumer, a YAML file (may be
// partial: missing fields take the schema defaults) and Hydra-style overrides `a.b=value`.
//
// Every problem is reported before any work starts, all of them at once, one per line of the
// core::Error message, each as `WHERE: key.path: expected ..., got ...`, where WHERE is
// `FILE:LINE:COL` (1-based), `override 'k=v'`, or just `FILE` for a missing required key.
// Checked: unknown keys (with the closest known key suggested), duplicate keys, wrong types,
// values out of range, bad choices, list lengths, YAML syntax.
//
// Values follow the YAML 1.2 core schema: `1e-4` is a double, `3` an integer (also accepted for a
// double field; `3.0` is not accepted for an integer field), `true`/`false` a bool, `[1, 2]` a
// list; a quoted scalar is always a string. Overrides parse their value the same way.
//
// Added keys: `+new.key=value` (or a top-level `+new.key: value` entry in a file, which is how
// to_yaml writes them) adds a key that is not in the schema. Added keys are NOT validated; they
// are kept, written by to_yaml, included in hash() and readable with the typed getters (which then
// check the type). Adding a key that exists is an error; `new.key=value` overrides an added key.
// When an override names the same key twice, the last one wins.
// Not supported: `defaults:` includes of other files, hex/octal integers.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace sixpack::core {

using ConfigValue = std::variant<int64_t, double, bool, std::string, std::vector<double>>;

// One leaf of the schema. `lo`/`hi` bound ints and doubles (inclusive); `choices` restricts a
// string (empty = any); `list_size` fixes a double list's length (0 = any).
struct ConfigField {
  std::string path;   // dotted, e.g. "train.lr"
  ConfigValue value;  // the default in a schema, the resolved value in a Config
  double lo = 0.0, hi = 0.0;
  int64_t int_lo = 0, int_hi = 0;
  std::vector<std::string> choices{};
  size_t list_size = 0;
  std::string doc{};
  bool required = false;  // must be given by the file or an override; the default is unused
  bool given = false;     // in a Config: the file or an override gave the value
};

class ConfigSchema {
 public:
  // Each add_* throws core::Error if the path clashes with an existing field or section, or the
  // default violates its own constraint (a programming error, reported at start-up).
  ConfigSchema& add_int(const std::string& path, int64_t def, int64_t lo, int64_t hi,
                        std::string doc);
  ConfigSchema& add_double(const std::string& path, double def, double lo, double hi,
                           std::string doc);
  ConfigSchema& add_bool(const std::string& path, bool def, std::string doc);
  ConfigSchema& add_string(const std::string& path, std::string def,
                           std::vector<std::string> choices, std::string doc);
  ConfigSchema& add_double_list(const std::string& path, std::vector<double> def, size_t n,
                                std::string doc);
  // Marks an existing field as required (no default is applied).
  ConfigSchema& require(const std::string& path);

  const std::vector<ConfigField>& fields() const { return fields_; }
  // Index of the field at `path`, or -1.
  int find(const std::string& path) const;
  // True when `path` is a proper prefix section of some field ("train" for "train.lr").
  bool is_section(const std::string& path) const;
  // One line per field: path, type, default, constraint, doc (for `--help`-style listings).
  std::string help() const;

 private:
  ConfigSchema& add(ConfigField field);
  std::vector<ConfigField> fields_;
};

class Config {
 public:
  // Reads `path` (YAML), then applies `overrides` in order; throws core::Error listing every
  // problem found.
  static Config load(const ConfigSchema& schema, const std::string& path,
                     const std::vector<std::string>& overrides = {});
  // Schema defaults plus overrides (no file).
  static Config defaults(const ConfigSchema& schema,
                         const std::vector<std::string>& overrides = {});
  // Parses YAML text; `name` is the file name used in messages.
  static Config parse(const ConfigSchema& schema, const std::string& yaml, const std::string& name,
                      const std::vector<std::string>& overrides = {});

  // Typed access. Throws core::Error for a path that is neither a schema field nor an added key,
  // or whose value has another type.
  int64_t get_int(const std::string& path) const;
  double get_double(const std::string& path) const;
  bool get_bool(const std::string& path) const;
  std::string get_string(const std::string& path) const;
  std::vector<double> get_double_list(const std::string& path) const;
  bool has(const std::string& path) const;

  // Resolved config as YAML, schema order, nested maps; added keys last as `+path: value`. Loading
  // it again gives the same Config. With docs, each field's doc string follows as a comment.
  enum class Comments { kNone, kDocs };
  std::string to_yaml(Comments comments = Comments::kNone) const;
  // 16 hex digits: FNV-1a 64 of to_yaml() without comments. Stable across runs and machines.
  std::string hash() const;
  // The same hash over the keys the file or an override gave (and the added ones) only. A run's
  // config.yaml lists every key its schema had, so resuming it with a schema that has gained keys
  // (which keep the former behaviour at their defaults) gives the hash the run was made with.
  std::string given_hash() const;
  // Writes to_yaml(kDocs) atomically (core/io.h), e.g. into the run directory.
  void save(const std::string& path) const;

  struct Added {
    std::string path;
    std::string yaml;  // the value as flow-style YAML text
  };
  const std::vector<ConfigField>& fields() const { return fields_; }
  const std::vector<Added>& added() const { return added_; }

 private:
  friend class ConfigResolver;
  const ConfigField& field(const std::string& path) const;
  ConfigValue added_value(const std::string& path, const ConfigValue& type_like) const;
  template <typename T>
  T get(const std::string& path, const char* type_name) const;

  std::vector<ConfigField> fields_;
  std::vector<Added> added_;
};

}  // namespace sixpack::core
