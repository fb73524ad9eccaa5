// Every op of autograd::op_names() must have a GRADCHECK_OP("name", ...) in some
// tests/autograd/*_gradcheck_test.cpp (see gradcheck_testing.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "autograd/ops.h"

namespace sixpack::autograd {
namespace {

std::set<std::string> checked_op_names() {
  const std::filesystem::path folder = std::filesystem::path(SIXPACK_TEST_DATA_DIR).parent_path();
  const std::regex marker(R"re(GRADCHECK_OP\(\s*"([A-Za-z0-9_]+)")re");
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string file = entry.path().filename().string();
    if (!file.ends_with("_gradcheck_test.cpp")) continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    // Markers in // comments do not count.
    const std::string s = std::regex_replace(text.str(), std::regex("//[^\n]*"), "");
    for (std::sregex_iterator it(s.begin(), s.end(), marker), end; it != end; ++it) {
      names.insert((*it)[1].str());
    }
  }
  return names;
}

TEST(OpCoverage, EveryOpHasAGradientCheck) {
  const std::set<std::string> checked = checked_op_names();
  ASSERT_FALSE(checked.empty()) << "no GRADCHECK_OP markers found next to "
                                << SIXPACK_TEST_DATA_DIR;
  for (const char* name : op_names()) {
    EXPECT_TRUE(checked.count(name)) << "op '" << name << "' has no GRADCHECK_OP(\"" << name
                                     << "\", ...) in tests/autograd/*_gradcheck_test.cpp";
  }
}

TEST(OpCoverage, MarkersNameRealOps) {
  const std::set<std::string> known(op_names().begin(), op_names().end());
  for (const std::string& name : checked_op_names()) {
    EXPECT_TRUE(known.count(name)) << "GRADCHECK_OP(\"" << name << "\") is not in op_names()";
  }
}

}  // namespace
}  // namespace sixpack::autograd
