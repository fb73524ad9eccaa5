#pragma once
// Small text helpers shared by the line-based parsers of user files.
#include <sstream>
#include <string>
#include <vector>

namespace sixpack::core {

// The whitespace-separated words of `line`, in order.
inline std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

}  // namespace sixpack::core
