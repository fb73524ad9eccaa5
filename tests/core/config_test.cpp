#include "core/config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/errors.h"
#include "tests/testing/error_of.h"

namespace sixpack::core {
namespace {

ConfigSchema test_schema() {
  ConfigSchema s;
  s.add_double("train.lr", 1e-4, 0, 1, "Adam learning rate")
      .add_int("train.epochs", 10, 1, 1000, "passes over the data")
      .add_bool("train.verbose", false, "log every step")
      .add_string("data.category", "mug", {"bottle", "bowl", "camera", "can", "laptop", "mug"},
                  "NOCS category")
      .add_string("data.root", "", {}, "dataset folder")
      .add_double_list("model.weights", {4, 3, 1}, 3, "loss weights")
      .add_int("seed", 0, 0, 1 << 30, "random seed");
  return s;
}

Config parse(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return Config::parse(test_schema(), yaml, "a.yaml", overrides);
}

using sixpack::testing::error_of;

std::string parse_error(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse(yaml, overrides); });
}

TEST(ConfigTest, DefaultsAndPartialFile) {
  const Config d = Config::defaults(test_schema());
  EXPECT_EQ(d.get_double("train.lr"), 1e-4);
  EXPECT_EQ(d.get_int("train.epochs"), 10);
  EXPECT_FALSE(d.get_bool("train.verbose"));
  EXPECT_EQ(d.get_string("data.category"), "mug");
  EXPECT_EQ(d.get_double_list("model.weights"), (std::vector<double>{4, 3, 1}));

  const Config c = parse("train:\n  lr: 0.001\n  verbose: true\nmodel:\n  weights: [1, 2.5, 3]\n");
  EXPECT_EQ(c.get_double("train.lr"), 0.001);
  EXPECT_TRUE(c.get_bool("train.verbose"));
  EXPECT_EQ(c.get_int("train.epochs"), 10);  // missing: schema default
  EXPECT_EQ(c.get_double_list("model.weights"), (std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(parse("train:\n  lr: 1\n").get_double("train.lr"), 1.0);  // an int for a double
  EXPECT_EQ(parse("").get_int("seed"), 0);                            // empty file
  EXPECT_EQ(parse("train:\n").get_int("train.epochs"), 10);           // empty section
}

TEST(ConfigTest, UnknownKeySuggestsClosest) {
  EXPECT_EQ(parse_error("train:\n  lrr: 0.1\n"),
            "a.yaml:2:3: train.lrr: expected a known key, got unknown key (did you mean "
            "'train.lr'?)");
  EXPECT_EQ(parse_error("lr: 0.1\n"),  // right leaf name, wrong section
            "a.yaml:1:1: lr: expected a known key, got unknown key (did you mean 'train.lr'?)");
  EXPECT_EQ(parse_error("train:\n  zzzzzzzz: 1\n"),
            "a.yaml:2:3: train.zzzzzzzz: expected a known key, got unknown key (known under "
            "'train': lr, epochs, verbose)");
  EXPECT_EQ(parse_error("zzzzzzzz: 1\n"),
            "a.yaml:1:1: zzzzzzzz: expected a known key, got unknown key (known at top level: "
            "train, data, model, seed)");
}

TEST(ConfigTest, DuplicateKeyNamesBothLines) {
  EXPECT_EQ(parse_error("train:\n  lr: 0.1\n  lr: 0.2\n"),
            "a.yaml:3:3: train.lr: expected each key once, got a duplicate (first at line 2)");
  EXPECT_EQ(parse_error("train:\n  lr: 0.1\ntrain:\n  epochs: 2\n"),
            "a.yaml:3:1: train: expected each key once, got a duplicate (first at line 1)");
}

TEST(ConfigTest, WrongType) {
  EXPECT_EQ(parse_error("train:\n  epochs: 2.5\n"),
            "a.yaml:2:11: train.epochs: expected an integer, got '2.5'");
  EXPECT_EQ(parse_error("train:\n  lr: abc\n"),
            "a.yaml:2:7: train.lr: expected a number, got 'abc'");
  EXPECT_EQ(parse_error("train:\n  lr: \"0.1\"\n"),  // quoted: a string
            "a.yaml:2:7: train.lr: expected a number, got \"0.1\"");
  EXPECT_EQ(parse_error("train:\n  verbose: yes\n"),
            "a.yaml:2:12: train.verbose: expected true or false, got 'yes'");
  EXPECT_EQ(parse_error("train: 3\n"), "a.yaml:1:8: train: expected a map, got '3'");
  EXPECT_EQ(parse_error("seed: [1]\n"), "a.yaml:1:7: seed: expected an integer, got a list");
  EXPECT_EQ(parse_error("data:\n  root:\n"), "a.yaml:2:3: data.root: expected a string, got null");
  EXPECT_EQ(parse_error("model:\n  weights: [1, x, 3]\n"),
            "a.yaml:2:16: model.weights: expected a list of 3 numbers, got 'x' at index 1");
  EXPECT_EQ(parse_error("train.lr: 0.1\n"),
            "a.yaml:1:1: train.lr: expected a key without dots (nest maps instead), got "
            "'train.lr'");
  EXPECT_EQ(parse_error("[1, 2]\n"), "a.yaml:1:1: (root): expected a map, got a list");
  EXPECT_EQ(parse_error("train:\n  \"\": 1\n"),
            "a.yaml:2:3: train: expected a non-empty scalar key, got \"\"");
}

TEST(ConfigTest, OutOfRangeAndBadChoice) {
  EXPECT_EQ(parse_error("train:\n  epochs: 0\n"),
            "a.yaml:2:11: train.epochs: expected an integer in [1, 1000], got '0'");
  EXPECT_EQ(parse_error("train:\n  lr: 2\n"),
            "a.yaml:2:7: train.lr: expected a number in [0, 1], got '2'");
  EXPECT_EQ(parse_error("train:\n  lr: .nan\n"),
            "a.yaml:2:7: train.lr: expected a number in [0, 1], got '.nan'");
  EXPECT_EQ(parse_error("data:\n  category: cup\n"),
            "a.yaml:2:13: data.category: expected one of 'bottle', 'bowl', 'camera', 'can', "
            "'laptop', 'mug', got 'cup'");
  EXPECT_EQ(parse_error("model:\n  weights: [1, 2]\n"),
            "a.yaml:2:12: model.weights: expected a list of 3 numbers, got 2");
}

TEST(ConfigTest, ReportsAllErrorsInOrder) {
  EXPECT_EQ(parse_error("train:\n  lr: 2\n  epoch: 3\nseed: -1\n", {"train.verbose=maybe"}),
            "a.yaml:2:7: train.lr: expected a number in [0, 1], got '2'\n"
            "a.yaml:3:3: train.epoch: expected a known key, got unknown key (did you mean "
            "'train.epochs'?)\n"
            "a.yaml:4:7: seed: expected an integer in [0, 1073741824], got '-1'\n"
            "override 'train.verbose=maybe': train.verbose: expected true or false, got 'maybe'");
}

TEST(ConfigTest, YamlSyntaxErrorHasPosition) {
  EXPECT_EQ(parse_error("train:\n  lr: [1,\nseed: 2\n"),
            "a.yaml:4:1: invalid YAML: end of sequence flow not found");
  EXPECT_EQ(parse_error("train:\n  lr: 1\n epochs: 2\n"),
            "a.yaml:3:2: invalid YAML: end of map not found");
}

TEST(ConfigTest, RequiredKey) {
  ConfigSchema s = test_schema();
  s.require("data.root");
  EXPECT_EQ(error_of([&] { Config::parse(s, "seed: 1\n", "a.yaml"); }),
            "a.yaml: data.root: expected a value (required key), got none");
  EXPECT_EQ(error_of([&] { Config::defaults(s); }),
            "defaults: data.root: expected a value (required key), got none");
  EXPECT_EQ(Config::defaults(s, {"data.root=/d"}).get_string("data.root"), "/d");
}

TEST(ConfigTest, OverridesParseAsYamlScalars) {
  const Config c =
      parse("train:\n  lr: 0.1\n", {"train.lr=3e-4", "train.verbose=true", "data.category=can",
                                    "model.weights=[1, 2, 3]", "data.root=", "seed=7", "seed=8"});
  EXPECT_EQ(c.get_double("train.lr"), 3e-4);  // the override wins over the file
  EXPECT_TRUE(c.get_bool("train.verbose"));
  EXPECT_EQ(c.get_string("data.category"), "can");
  EXPECT_EQ(c.get_double_list("model.weights"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.get_string("data.root"), "");
  EXPECT_EQ(c.get_int("seed"), 8);  // the last one wins
  const Config section = parse("", {"train={lr: 0.5, epochs: 3}"});
  EXPECT_EQ(section.get_double("train.lr"), 0.5);
  EXPECT_EQ(section.get_int("train.epochs"), 3);
}

TEST(ConfigTest, OverrideErrors) {
  EXPECT_EQ(parse_error("", {"train.epochs=2.5"}),
            "override 'train.epochs=2.5': train.epochs: expected an integer, got '2.5'");
  EXPECT_EQ(parse_error("", {"train.lr"}), "override 'train.lr': expected KEY=VALUE, got no '='");
  EXPECT_EQ(parse_error("", {"=1"}), "override '=1': expected KEY=VALUE, got an empty key");
  EXPECT_EQ(parse_error("", {"train.lrr=1"}),
            "override 'train.lrr=1': train.lrr: expected a known key, got unknown key (did you "
            "mean 'train.lr'?)");
  EXPECT_EQ(parse_error("", {"train.lr="}),
            "override 'train.lr=': train.lr: expected a number, got \"\"");
  EXPECT_EQ(parse_error("", {"model.weights=[1,"}),
            "override 'model.weights=[1,': model.weights: expected a YAML value, got invalid "
            "YAML: end of sequence flow not found");
  EXPECT_EQ(parse_error("", {"+train.lr=1"}),
            "override '+train.lr=1': train.lr: expected a new key, got a key of the schema (drop "
            "the '+' to override it)");
  EXPECT_EQ(parse_error("", {"+train.lr.x=1"}),
            "override '+train.lr.x=1': train.lr.x: expected a new key, got a key below the value "
            "'train.lr'");
  EXPECT_EQ(parse_error("", {"+a=1", "+a=2"}),
            "override '+a=2': a: expected a new key, got a key added before (drop the '+' to "
            "override it)");
  EXPECT_EQ(parse_error("", {"+a b=1"}),
            "override '+a b=1': +a b: expected a dotted key of [A-Za-z0-9_-], got 'a b'");
}

// A flow list of a few hundred characters whose aliases expand to 10^levels scalars.
std::string alias_bomb(int levels) {
  std::string text = "[&l0 [x, x, x, x, x, x, x, x, x, x]";
  for (int i = 1; i < levels; ++i) {
    const std::string alias = fmt::format("*l{}", i - 1);
    text += fmt::format(", &l{} [{}]", i, fmt::join(std::vector<std::string>(10, alias), ", "));
  }
  return text + "]";
}

// Hostile input: long scalars (std::regex once overflowed the stack on them), alias bombs, deep
// nesting and a second document are each one error naming where, never a crash or a hang.
TEST(ConfigTest, LimitsNameTheKeyAndPosition) {
  const std::string long_number(50000, '1');
  EXPECT_EQ(parse_error("seed: " + long_number + "\n"),
            "a.yaml:1:7: seed: expected a scalar of at most 4096 characters, got 50000");
  EXPECT_THAT(parse_error("", {"seed=" + long_number}),
              ::testing::HasSubstr("... (50005 characters)': seed: expected a scalar of at most "
                                   "4096 characters, got 50000"));
  EXPECT_THAT(parse_error("", {std::string(60000, 'a') + "=1"}),
              ::testing::HasSubstr("expected a key of at most 4096 characters, got 60000"));
  EXPECT_THAT(parse_error("+bomb: " + alias_bomb(6) + "\n"), ::testing::HasSubstr("a.yaml:1:"));
  EXPECT_THAT(
      parse_error("+bomb: " + alias_bomb(6) + "\n"),
      ::testing::HasSubstr("+bomb: expected at most 100000 YAML nodes with aliases expanded"));
  EXPECT_THAT(
      parse_error("", {"+x=" + alias_bomb(6)}),
      ::testing::HasSubstr("': +x: expected at most 100000 YAML nodes with aliases expanded"));
  EXPECT_EQ(parse_error("seed: " + std::string(40, '[') + std::string(40, ']') + "\n"),
            "a.yaml:1:39: seed: expected maps and lists nested at most 32 deep, got deeper");
  EXPECT_EQ(parse_error("seed: 1\n---\nseed: 2\n"),
            "a.yaml:3:1: (root): expected one YAML document, got more (after '---', or text "
            "after the first value)");
  // yaml-cpp's LoadAll never returns on these (fuzz/config_fuzz).
  EXPECT_THAT(parse_error("{seed: 1},\n"), ::testing::HasSubstr("expected one YAML document"));
  EXPECT_THAT(parse_error("", {"model.weights=[1, 2],"}),
              ::testing::HasSubstr("expected one YAML document"));
}

TEST(ConfigTest, NumbersAreMatchedWithoutRegexes) {
  const Config c = parse("", {"train.lr=.5e-1", "seed=+12", "model.weights=[1., -.5, 2E+2]"});
  EXPECT_EQ(c.get_double("train.lr"), 0.05);
  EXPECT_EQ(c.get_int("seed"), 12);
  EXPECT_EQ(c.get_double_list("model.weights"), (std::vector<double>{1, -0.5, 200}));
  for (const char* bad : {".", "1e", "e1", "+-1", "1.2.3", "--1", "1e+", ".e1"}) {
    EXPECT_THAT(parse_error("", {std::string("train.lr=") + bad}),
                ::testing::HasSubstr("expected a number"))
        << bad;
  }
}

TEST(ConfigTest, DirectoryIsNotAConfigFile) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(error_of([&] { Config::load(test_schema(), dir); }),
            dir + ": is a directory, expected a file");
}

TEST(ConfigTest, AddedKeys) {
  const Config c = parse("", {"+new.key=1", "+new.list=[1, 2]", "+note=a, b", "new.key=5"});
  EXPECT_EQ(c.get_int("new.key"), 5);  // overriding an added key
  EXPECT_EQ(c.get_double("new.key"), 5.0);
  EXPECT_EQ(c.get_double_list("new.list"), (std::vector<double>{1, 2}));
  EXPECT_EQ(c.get_string("note"), "a, b");
  EXPECT_TRUE(c.has("new.key"));
  EXPECT_FALSE(c.has("new"));
  EXPECT_EQ(error_of([&] { c.get_bool("new.key"); }),
            "config: +new.key: expected true or false, got '5'");
  EXPECT_EQ(error_of([&] { c.get_int("nope"); }),
            "config: no key 'nope' (neither in the schema nor added with +)");
  EXPECT_EQ(error_of([&] { c.get_int("train.lr"); }),
            "config: 'train.lr' is a number, not an integer");
}

TEST(ConfigTest, ToYamlIsOrderedAndRoundTrips) {
  EXPECT_EQ(Config::defaults(test_schema()).to_yaml(),
            "train:\n"
            "  lr: 0.0001\n"
            "  epochs: 10\n"
            "  verbose: false\n"
            "data:\n"
            "  category: \"mug\"\n"
            "  root: \"\"\n"
            "model:\n"
            "  weights: [4.0, 3.0, 1.0]\n"
            "seed: 0\n");
  const Config c = parse("", {"train.lr=1", "data.root=\"we: \\\"ird\\\" #x\\n2\"",
                              "+x.y=[a, 'b,c', 3]", "+s='7'", "+n=12", "seed=123"});
  const std::string yaml = c.to_yaml();
  EXPECT_NE(yaml.find("  lr: 1.0\n"), std::string::npos);
  EXPECT_NE(yaml.find("+x.y: [a, \"b,c\", 3]\n"), std::string::npos);
  const Config again = parse(yaml);
  EXPECT_EQ(again.to_yaml(), yaml);
  EXPECT_EQ(again.get_string("data.root"), "we: \"ird\" #x\n2");
  EXPECT_EQ(again.get_string("s"), "7");
  EXPECT_EQ(again.get_int("n"), 12);
  EXPECT_EQ(error_of([&] { again.get_int("s"); }), "config: +s: expected an integer, got \"7\"");
  EXPECT_EQ(parse(c.to_yaml(Config::Comments::kDocs)).to_yaml(), yaml);
}

TEST(ConfigTest, SaveAndLoadFile) {
  const std::string dir = ::testing::TempDir() + "/config_test";
  const Config c = parse("", {"train.epochs=42"});
  c.save(dir + "/config.yaml");
  const Config loaded = Config::load(test_schema(), dir + "/config.yaml", {"seed=3"});
  EXPECT_EQ(loaded.get_int("train.epochs"), 42);
  EXPECT_EQ(loaded.get_int("seed"), 3);
  EXPECT_NE(error_of([&] {
              Config::load(test_schema(), dir + "/missing.yaml");
            }).find(dir + "/missing.yaml"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ConfigTest, HashIsStableAndTracksValues) {
  const Config d = Config::defaults(test_schema());
  EXPECT_EQ(d.hash(), Config::defaults(test_schema()).hash());
  EXPECT_EQ(d.hash(), parse(d.to_yaml(Config::Comments::kDocs)).hash());
  EXPECT_EQ(d.hash(), parse("train:\n  lr: 1.0e-4\n").hash());  // same value, other spelling
  EXPECT_NE(d.hash(), parse("", {"train.lr=2e-4"}).hash());
  EXPECT_NE(d.hash(), parse("", {"+extra=1"}).hash());
  EXPECT_EQ(d.hash().size(), 16u);
  // A fixed value: configs hashed by an earlier build must keep their hash.
  EXPECT_EQ(d.hash(), "cccddf0946bf27fc");
}

// A run's config.yaml read by a schema that has since gained a key hashes, over its given keys,
// as the run's config did; a changed value still changes it.
TEST(ConfigTest, GivenHashIgnoresKeysTheFileDoesNotName) {
  const Config run = Config::defaults(test_schema(), {"train.lr=2e-4"});
  ConfigSchema grown = test_schema();
  grown.add_int("train.new_key", 7, 0, 10, "added after the run was made");
  const std::string yaml = run.to_yaml(Config::Comments::kDocs);
  const Config resumed = Config::parse(grown, yaml, "config.yaml");
  EXPECT_EQ(resumed.given_hash(), run.hash());
  EXPECT_NE(resumed.hash(), run.hash());
  EXPECT_EQ(resumed.get_int("train.new_key"), 7);
  EXPECT_NE(Config::parse(grown, yaml, "config.yaml", {"train.lr=3e-4"}).given_hash(), run.hash());
  EXPECT_NE(Config::parse(grown, yaml, "config.yaml", {"train.new_key=8"}).given_hash(),
            run.hash());
}

TEST(ConfigTest, HelpAndDocComments) {
  ConfigSchema s = test_schema();
  s.require("data.root");
  const std::string help = s.help();
  EXPECT_EQ(help.substr(0, help.find('\n')),
            "train.lr: a number in [0, 1], default 0.0001. Adam learning rate");
  EXPECT_NE(help.find("data.category: a string one of bottle|bowl|camera|can|laptop|mug, default "
                      "\"mug\". NOCS category\n"),
            std::string::npos);
  EXPECT_NE(help.find("data.root: a string, required. dataset folder\n"), std::string::npos);
  EXPECT_NE(Config::defaults(test_schema())
                .to_yaml(Config::Comments::kDocs)
                .find("  lr: 0.0001  # Adam learning rate\n"),
            std::string::npos);
}

TEST(ConfigTest, SchemaRejectsBadDeclarations) {
  ConfigSchema s;
  s.add_int("a.b", 1, 0, 2, "");
  EXPECT_EQ(error_of([&] { s.add_int("a.b", 1, 0, 2, ""); }),
            "config schema: 'a.b' declared twice");
  EXPECT_EQ(error_of([&] { s.add_int("a", 1, 0, 2, ""); }),
            "config schema: 'a' is already a section");
  EXPECT_EQ(error_of([&] { s.add_int("a.b.c", 1, 0, 2, ""); }),
            "config schema: 'a.b.c' is below the value 'a.b'");
  EXPECT_EQ(error_of([&] { s.add_double("x", 5, 0, 1, ""); }),
            "config schema: default of 'x': expected a number in [0, 1], got '5.0'");
  EXPECT_EQ(error_of([&] {
              s.add_string("y", "z", {"p", "q"}, "");
            }),
            "config schema: default of 'y': expected one of 'p', 'q', got \"z\"");
  EXPECT_EQ(error_of([&] { s.require("nope"); }), "config schema: require('nope'): no such field");
}

}  // namespace
}  // namespace sixpack::core
